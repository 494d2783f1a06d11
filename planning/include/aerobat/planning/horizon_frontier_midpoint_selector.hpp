#pragma once
/// \file horizon_frontier_midpoint_selector.hpp
/// Thesis §6.4.1, Algorithm 3: if the smoothed RRT path crosses a frontier of the current
/// map, the horizon point is that frontier's mean cell (the thesis' "midpoint"), at the path's
/// height, with the path's velocity at the crossing; otherwise the time-horizon point
/// (TimeHorizonSelector: T_H along the path, or the goal). Trajectories planned to it stay in
/// known space when the planner treats unknown cells as obstacles (UnknownPolicy::kOccupied).
///
/// The mean of a curved frontier can fall outside free space; then the group's cell nearest
/// to its mean is used instead (still on the frontier, known free). HorizonPoint::t_s and s_m
/// are those of the crossing on the path (the time the path takes to reach the frontier).

#include "aerobat/planning/horizon_frontier_options.hpp"
#include "aerobat/planning/horizon_selector.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"

namespace aerobat::planning {

/// Not thread-safe (frontier search scratch); the planning task owns it.
class FrontierMidpointSelector final : public HorizonSelector {
 public:
  explicit FrontierMidpointSelector(const FrontierHorizonOptions& options = {});
  /// Uses context.frontiers when given (computed on the current grid), else searches the
  /// current grid (context.current_grid, or context.map's) from context.p_vehicle_W. With no
  /// map at all it falls back to the time horizon.
  HorizonPoint select(const TimedPath& path, const HorizonContext& context) override;
  [[nodiscard]] HorizonMethod method() const noexcept override { return HorizonMethod::kFrontierMidpoint; }

 private:
  FrontierHorizonOptions options_;
  TimeHorizonSelector time_;
  mapping::FrontierSearch search_;
  mapping::FrontierSet own_;  ///< frontiers found by search_ when the context has none
};

}  // namespace aerobat::planning
