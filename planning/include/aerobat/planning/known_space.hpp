#pragma once
/// \file known_space.hpp
/// The obstacle field of the frontier methods (thesis §6.4.1: "trajectories planned to the
/// frontier midpoints will be completely contained within known regions of the map"): the
/// distance field of the current grid with unknown cells counted as obstacles, so the
/// transcription's d(x) ≥ r keeps every knot at least r inside space the sensor has seen free.
///
/// The vehicle's own surroundings are the one exception. A forward-looking sensor has not seen
/// the cells beside and behind the vehicle at launch (a 60° LIDAR fan starts at its apex), so
/// with unknown = obstacle the start state itself would violate the constraint. Cells within
/// `footprint_m` of the vehicle count as free: it is flying there. Farther cells keep what the
/// sensor says, unless `free_dilation_m` > 0 (planner.known_space_dilation_m): then unknown
/// cells that close to a cell seen free count as free too. A narrow fan sees an open room as
/// a wedge, with a shadow behind each pillar; unknown = obstacle then walls the vehicle into
/// the wedge, and the turn to an exit beside it runs through cells the fan has not swept
/// yet. Dilation lets a plan cut the wedge's edges and the shadows' near parts by that much;
/// walls the sensor has seen stay walls.

#include <Eigen/Core>

#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::planning {

/// `grid` with the unknown cells within `footprint_m` of `p_vehicle_W` set free (free and
/// occupied cells are kept as they are).
[[nodiscard]] mapping::OccupancyGrid2D withVehicleFootprint(const mapping::OccupancyGrid2D& grid,
                                                            const Eigen::Vector2d& p_vehicle_W, double footprint_m);

/// Whether any cell within `radius_m` of `p_W` is unknown (withVehicleFootprint would change
/// the grid there).
[[nodiscard]] bool anyUnknownWithin(const mapping::OccupancyGrid2D& grid, const Eigen::Vector2d& p_W,
                                    double radius_m);

/// `grid` with the unknown cells within `dilation_m` of a known free cell set free (free and
/// occupied cells are kept as they are).
[[nodiscard]] mapping::OccupancyGrid2D withFreeDilation(const mapping::OccupancyGrid2D& grid, double dilation_m);

/// Distance field of withVehicleFootprint(grid, ...) with unknown cells as obstacles: one
/// cv::distanceTransform pair, O(cells) (cost: docs/benchmarks.md). With `free_dilation_m` > 0
/// the grid is first withFreeDilation(grid, free_dilation_m) (one more distance transform).
[[nodiscard]] mapping::DistanceField2D knownSpaceField(const mapping::OccupancyGrid2D& grid,
                                                       const Eigen::Vector2d& p_vehicle_W, double footprint_m,
                                                       double free_dilation_m = 0.0);

}  // namespace aerobat::planning
