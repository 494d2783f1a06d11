#include "aerobat/planning/known_space.hpp"

#include <cmath>

namespace aerobat::planning {

mapping::OccupancyGrid2D withVehicleFootprint(const mapping::OccupancyGrid2D& grid,
                                              const Eigen::Vector2d& p_vehicle_W, double footprint_m) {
  mapping::OccupancyGrid2D out = grid;
  if (grid.empty() || !(footprint_m > 0.0)) return out;
  const mapping::CellIndex c = grid.worldToCell(p_vehicle_W);
  const int r = static_cast<int>(std::ceil(footprint_m / grid.resolution()));
  const double r2 = footprint_m * footprint_m;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const mapping::CellIndex q{c.col + dc, c.row + dr};
      if (!grid.contains(q) || grid.at(q) != mapping::CellState::kUnknown) continue;
      if ((grid.cellCenter(q) - p_vehicle_W).squaredNorm() <= r2) out.set(q, mapping::CellState::kFree);
    }
  }
  return out;
}

mapping::DistanceField2D knownSpaceField(const mapping::OccupancyGrid2D& grid, const Eigen::Vector2d& p_vehicle_W,
                                         double footprint_m) {
  return mapping::DistanceField2D(withVehicleFootprint(grid, p_vehicle_W, footprint_m),
                                  mapping::UnknownPolicy::kOccupied);
}

}  // namespace aerobat::planning
