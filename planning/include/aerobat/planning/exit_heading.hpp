#pragma once
/// \file exit_heading.hpp
/// The heading a hold should take when a plan runs out without a successor: from the plan's
/// end, the smallest turn whose ray stays `clear_m` in free space, else the longest ray.
///
/// A plan to a frontier ends where the map ends — in a corridor's corner, at the frontier
/// round the corner, heading at the corner's outer wall, because the next plan was to turn the
/// rest of the way. When no next plan comes (the planner failed for a few cycles), the hold that
/// flies straight on meets that wall. The planner knows the way on; control does not read the
/// map. So with planner.exit_clear_m > 0 every policy carries this heading
/// (TvlqrPolicy::exit_heading_rad) and the hold turns to it. The planner casts the rays in the
/// RRT's field (unknown = free), so the corridor round the corner counts as open before the
/// sensor has seen it all.
///
/// Pure function of its inputs; any thread.

#include <Eigen/Core>

#include "aerobat/mapping/distance_field.hpp"

namespace aerobat::planning {

struct ExitHeadingOptions {
  /// planner.exit_clear_m: free length (m) a heading needs to count as a way out; 0 (the
  /// default: on the fault campaign it changed successes only within noise, docs/usage.md) =
  /// no exit heading (policies carry NaN and holds fly as control.hold_turn_s says).
  double clear_m = 0.0;
  /// planner.exit_max_turn_rad: the largest turn from the plan's final heading considered.
  double max_turn_rad = 2.0;
  double step_rad = 0.0872664626;  ///< candidate spacing (5°)
  double sample_m = 0.1;           ///< ray sampling step
};

/// Free length (m, at most `max_m`) from `p_W` along `heading_rad` before the field falls
/// below `radius_m`: 0 when `p_W` itself is closer than that.
[[nodiscard]] double freeRayLength(const mapping::DistanceField2D& field, const Eigen::Vector2d& p_W,
                                   double heading_rad, double radius_m, double max_m, double sample_m);

/// The exit heading from `p_W` at `yaw_rad` (rad, wrapped to (−π, π]): candidates at
/// yaw + k·step for |k·step| ≤ max_turn, taken in order of |turn| (left before right at equal
/// turns); the first whose ray is ≥ clear_m free wins, else the one with the longest ray
/// (the smaller turn on ties). NaN when clear_m is 0 or an input is not finite.
[[nodiscard]] double exitHeading(const mapping::DistanceField2D& field, const Eigen::Vector2d& p_W, double yaw_rad,
                                 double radius_m, const ExitHeadingOptions& options);

}  // namespace aerobat::planning
