#pragma once
/// \file report_svg.hpp
/// report.svg of a run (DESIGN.md §5): top-down view with the true walls, observed cells,
/// frontiers, RRT and smoothed paths, planned and flown trajectories (like thesis Fig. 6.x);
/// per-task execution-time histograms against their deadlines; estimation error over time.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aerobat::apps {

/// A 2D grid of cells; `cells[row * width + col]`, row 0 at the bottom (y = origin_y).
struct ReportGrid {
  int width = 0;
  int height = 0;
  double resolution = 0.1;
  double origin_x = 0.0;
  double origin_y = 0.0;
  /// 0 unknown/free-as-background, 1 free (observed), 2 occupied.
  std::vector<std::uint8_t> cells;
};

/// One histogram bucket: [lo_us, hi_us) holds `count` values.
struct HistogramBin {
  double lo_us = 0.0;
  double hi_us = 0.0;
  unsigned long long count = 0;
};

struct TaskTiming {
  std::string name;
  double deadline_us = 0.0;
  double p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
  unsigned long long cycles = 0, misses = 0;
  /// Non-empty histogram buckets, ascending.
  std::vector<HistogramBin> histogram;
};

struct ReportData {
  std::string title;
  ReportGrid true_walls;  ///< cells == 2 are walls
  ReportGrid observed;    ///< optional (empty: not drawn)
  std::vector<Eigen::Vector2d> frontier_cells;
  std::vector<std::vector<Eigen::Vector2d>> rrt_paths;       ///< a few, most recent last
  std::vector<std::vector<Eigen::Vector2d>> smoothed_paths;
  std::vector<std::vector<Eigen::Vector2d>> planned;         ///< accepted trajectories
  std::vector<Eigen::Vector2d> flown;                        ///< truth
  std::vector<Eigen::Vector2d> estimated;                    ///< estimator output (optional)
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double goal_tolerance_m = 0.5;
  std::vector<Eigen::Vector2d> collisions;
  std::vector<TaskTiming> tasks;
  /// (t_s, position error m); empty when the estimator is the truth.
  std::vector<std::pair<double, double>> position_error;
  /// 3 sigma of the position error (m), parallel to position_error; empty when the estimator
  /// keeps no covariance (imu dead reckoning).
  std::vector<double> position_3sigma_m;
  std::string estimator = "truth";  ///< names the error plot
  /// (t_s, Σσ of the frame's tracked features) per camera frame the estimator saw (thesis
  /// Fig. 5.12); empty: no plot.
  std::vector<std::pair<double, double>> visibility;
  std::vector<std::string> notes;  ///< lines printed under the title (outcome, figures)
};

/// Render the report as a standalone SVG document.
[[nodiscard]] std::string renderReportSvg(const ReportData& data);

}  // namespace aerobat::apps
