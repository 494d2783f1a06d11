#pragma once
/// \file horizon_selector.hpp
/// Horizon point selection: where along the time-parametrised smoothed RRT path the direct
/// transcription's end state goes (thesis §4.3, and §6.4 for the mapping variants). One
/// interface, one implementation per method, chosen by `planner.horizon`.

#include <cstdint>
#include <memory>
#include <string_view>

#include <Eigen/Core>

#include "aerobat/core/time.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"
#include "aerobat/planning/horizon_frontier_options.hpp"
#include "aerobat/planning/path_timed.hpp"
#include "aerobat/planning/planning_options.hpp"

namespace aerobat::planning {

/// Which rule produced a horizon point.
enum class HorizonRule : std::uint8_t {
  kTimeHorizon,         ///< the point at T_H along the path (thesis §4.3)
  kGoal,                ///< the path reaches the goal before T_H: the goal
  kPathEnd,             ///< the path ends before T_H short of the goal (approximate RRT)
  kFrontierMidpoint,    ///< mean cell of the first frontier the path crosses (thesis §6.4.1)
  kFrontierIntersection,  ///< where the predicted-map path crosses a frontier (thesis §6.4.3)
  kSensingGap,          ///< the time horizon on a sensing-gap path (NmpcOptions::sensing_gap_s)
};

const char* horizonRuleName(HorizonRule r) noexcept;

struct HorizonPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< position, m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< velocity (path tangent × v(s)), m/s
  double t_s = 0.0;                               ///< time along the path
  double s_m = 0.0;                               ///< arc length along the path
  HorizonRule rule = HorizonRule::kTimeHorizon;
  /// The selected point lay outside known free space and was moved back along the path to
  /// the last point inside it (NmpcPlanner, with PlanRequest::known_field).
  bool clipped_to_known = false;
};

/// Everything a selector may look at besides the path.
struct HorizonContext {
  std::shared_ptr<const mapping::MapSnapshot> map;   ///< map the path was planned on (may be null)
  /// The current observed map, when the path was planned on another one (frontier_prediction:
  /// `map` is the predicted map). Null: `map`'s grid is the current map. Must outlive select().
  const mapping::OccupancyGrid2D* current_grid = nullptr;
  /// Frontier groups of the current map (thesis §6.3: cells, mean cell), e.g. found once per
  /// cycle by mapping::FrontierSearch. Null: the frontier selectors search themselves.
  std::shared_ptr<const mapping::FrontierSet> frontiers;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  ///< mission goal, m
  double goal_tolerance_m = 0.5;                     ///< the end of the path counts as the goal within this
  double time_horizon_s = 1.0;                       ///< T_H
  Eigen::Vector3d p_vehicle_W = Eigen::Vector3d::Zero();  ///< current (predicted) vehicle position
  core::TimeNs t_now_ns = 0;                         ///< planning cycle time (monotonic ns)
  /// The frontier group the planner chose to fly to (FrontierChooser; index into
  /// `frontiers`), or kNoGroup. When set, the frontier selectors take only a crossing of
  /// that group (else they fall back to the time horizon).
  std::int32_t chosen_group = mapping::FrontierSet::kNoGroup;
};

class HorizonSelector {
 public:
  virtual ~HorizonSelector() = default;
  /// Pick the horizon point on `path` (non-empty). Called from the planning task only.
  virtual HorizonPoint select(const TimedPath& path, const HorizonContext& context) = 0;
  [[nodiscard]] virtual HorizonMethod method() const noexcept = 0;
};

/// The selector for `options.method` when it needs no more than HorizonOptions (time).
/// Throws core::ConfigError for the frontier methods, which need their own options: use the
/// overload below.
std::unique_ptr<HorizonSelector> makeHorizonSelector(const HorizonOptions& options);
/// The selector for any method (thesis §4.3, §6.4.1, §6.4.3).
std::unique_ptr<HorizonSelector> makeHorizonSelector(const HorizonOptions& options,
                                                     const FrontierHorizonOptions& frontier);

}  // namespace aerobat::planning
