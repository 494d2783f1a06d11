#pragma once
/// \file campaign_paths_svg.hpp
/// `DIR/<setting>.paths.svg` of `aerobat campaign`: every run's flown path of one setting over
/// the world's walls (the thesis' Fig. 6.x / 7.4 style): reached in blue, collided in red with
/// the collision point marked ×, every other outcome (timeout, aborted, no result) grey.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/apps/report_svg.hpp"

namespace aerobat::apps {

/// One run of a setting, as its picture draws it.
struct CampaignRunPath {
  unsigned long seed = 0;
  std::string outcome;                       ///< reached | collided | timeout | aborted; empty: no result
  std::vector<Eigen::Vector2d> flown;        ///< true x, y, thinned to points ≥ 5 cm apart (and the last)
  std::optional<Eigen::Vector2d> collision;  ///< a collided run: where
};

/// The run in `run_dir`: its path from trajectory.csv (columns t, true_x, true_y, found by
/// name) and, when `outcome` is collided, the truth sample at the time of the collision event
/// in events.jsonl (the last sample when no such event was written). Files that are missing or
/// unreadable give an empty path (a run that crashed before writing any).
[[nodiscard]] CampaignRunPath readCampaignRunPath(const std::filesystem::path& run_dir, unsigned long seed,
                                                  const std::string& outcome);

struct CampaignPathsPicture {
  std::string title;
  std::vector<std::string> notes;  ///< lines under the title
  ReportGrid walls;                ///< cells == 2 are walls
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double goal_tolerance_m = 0.5;
  std::vector<CampaignRunPath> runs;
};

/// The picture as a standalone SVG document. Each path is a polyline of class `path` and its
/// outcome class (`reached`, `collided` or `other`) with the run's seed in `data-seed`; each
/// collision mark (×) is a group of class `collision` with the seed in `data-seed`.
[[nodiscard]] std::string renderCampaignPathsSvg(const CampaignPathsPicture& picture);

/// The stroke of a path of `outcome`: blue reached, red collided, grey the rest.
[[nodiscard]] const char* campaignPathColor(const std::string& outcome);

}  // namespace aerobat::apps
