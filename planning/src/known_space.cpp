#include "aerobat/planning/known_space.hpp"

#include <cmath>
#include <utility>
#include <vector>

namespace aerobat::planning {

namespace {

/// Call fn(cell) for each unknown cell of `grid` within `radius_m` of `p_W` (rows, then
/// columns, in increasing order) until fn returns false.
template <typename Fn>
void forEachUnknownWithin(const mapping::OccupancyGrid2D& grid, const Eigen::Vector2d& p_W, double radius_m, Fn&& fn) {
  if (grid.empty() || !(radius_m > 0.0)) return;
  const mapping::CellIndex c = grid.worldToCell(p_W);
  const int r = static_cast<int>(std::ceil(radius_m / grid.resolution()));
  const double r2 = radius_m * radius_m;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const mapping::CellIndex q{c.col + dc, c.row + dr};
      if (!grid.contains(q) || grid.at(q) != mapping::CellState::kUnknown) continue;
      if ((grid.cellCenter(q) - p_W).squaredNorm() <= r2 && !fn(q)) return;
    }
  }
}

}  // namespace

mapping::OccupancyGrid2D withVehicleFootprint(const mapping::OccupancyGrid2D& grid,
                                              const Eigen::Vector2d& p_vehicle_W, double footprint_m) {
  mapping::OccupancyGrid2D out = grid;
  forEachUnknownWithin(grid, p_vehicle_W, footprint_m, [&](const mapping::CellIndex& q) {
    out.set(q, mapping::CellState::kFree);
    return true;
  });
  return out;
}

bool anyUnknownWithin(const mapping::OccupancyGrid2D& grid, const Eigen::Vector2d& p_W, double radius_m) {
  bool any = false;
  forEachUnknownWithin(grid, p_W, radius_m, [&](const mapping::CellIndex&) {
    any = true;
    return false;
  });
  return any;
}

mapping::OccupancyGrid2D withFreeDilation(const mapping::OccupancyGrid2D& grid, double dilation_m) {
  mapping::OccupancyGrid2D out = grid;
  if (grid.empty() || !(dilation_m > 0.0)) return out;
  const int r = static_cast<int>(std::floor(dilation_m / grid.resolution() + 1e-9));
  const double r2 = (dilation_m / grid.resolution()) * (dilation_m / grid.resolution()) + 1e-9;  // cells²
  std::vector<std::pair<int, int>> disc;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      if (dc * dc + dr * dr <= r2) disc.emplace_back(dc, dr);
    }
  }
  const auto unknown = [&](int col, int row) {
    return grid.contains(col, row) && grid.at(col, row) == mapping::CellState::kUnknown;
  };
  // Stamp a disc over the unknown cells around every free cell that borders unknown space
  // (the cells farther inside are no closer to any unknown cell).
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      if (grid.at(col, row) != mapping::CellState::kFree) continue;
      if (!unknown(col + 1, row) && !unknown(col - 1, row) && !unknown(col, row + 1) && !unknown(col, row - 1)) continue;
      for (const auto& [dc, dr] : disc) {
        if (unknown(col + dc, row + dr)) out.set(col + dc, row + dr, mapping::CellState::kFree);
      }
    }
  }
  return out;
}

mapping::DistanceField2D knownSpaceField(const mapping::OccupancyGrid2D& grid, const Eigen::Vector2d& p_vehicle_W,
                                         double footprint_m, double free_dilation_m) {
  if (free_dilation_m > 0.0) {
    return mapping::DistanceField2D(withVehicleFootprint(withFreeDilation(grid, free_dilation_m), p_vehicle_W, footprint_m),
                                    mapping::UnknownPolicy::kOccupied);
  }
  return mapping::DistanceField2D(withVehicleFootprint(grid, p_vehicle_W, footprint_m),
                                  mapping::UnknownPolicy::kOccupied);
}

}  // namespace aerobat::planning
