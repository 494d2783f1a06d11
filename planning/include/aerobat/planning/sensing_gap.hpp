#pragma once
/// \file sensing_gap.hpp
/// Geometry of the planner's sensing-gap dead reckoning (NmpcOptions::sensing_gap_s): which
/// way a stale frontier opens, and which way the corridor it ends runs.
///
/// In a camera blackout the map stops growing with its frontier a few metres ahead; the
/// vehicle, which cannot stop, continues its last plan past it. The way on is the corridor's
/// as far as the map can tell: out through the middle of the frontier the plan ended at,
/// along the walls beside it where there are two straight ones, else along the frontier's
/// own normal (which leans towards the sides of the sensor's wedge).
///
/// Pure functions of their inputs; any thread.

#include <optional>

#include <Eigen/Core>

#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::planning {

/// Where a frontier group is and which way it opens into unknown space.
struct FrontierOpening {
  Eigen::Vector2d middle_W = Eigen::Vector2d::Zero();  ///< centre of its cell nearest its mean
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();    ///< unit: the mean of its cells' steps to unknown 4-neighbours
};

/// The opening of the frontier group with a cell nearest `p_W`, within `radius_m`. Nothing
/// without such a group (or frontiers of another grid), or when its steps cancel.
[[nodiscard]] std::optional<FrontierOpening> frontierOpening(const mapping::OccupancyGrid2D& grid,
                                                             const mapping::FrontierSet& frontiers,
                                                             const Eigen::Vector2d& p_W, double radius_m);

/// The direction of the walls within `radius_m` of `p_W` (unit, either sign), from the
/// structure tensor of the distance field's gradient over the known free cells there: in a
/// corridor every gradient points across it, from either wall alike, so the tensor's minor
/// axis runs along it. Nothing with fewer than 20 such cells, or where the gradients do not
/// agree on one axis (major eigenvalue < 4 × minor: a room, a corner seen from inside).
[[nodiscard]] std::optional<Eigen::Vector2d> corridorAxis(const mapping::OccupancyGrid2D& grid,
                                                          const mapping::DistanceField2D& field,
                                                          const Eigen::Vector2d& p_W, double radius_m);

/// The way on past a stale frontier: the corridor's axis (signed along `normal`) when it is
/// within acos(0.7) ≈ 46° of the frontier's normal, else the normal.
[[nodiscard]] Eigen::Vector2d wayOn(const FrontierOpening& opening, const std::optional<Eigen::Vector2d>& axis);

}  // namespace aerobat::planning
