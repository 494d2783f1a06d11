#include "aerobat/planning/horizon_frontier_crossing.hpp"

#include <cmath>
#include <limits>

namespace aerobat::planning {
namespace {

using mapping::CellIndex;
using mapping::CellState;
using mapping::FrontierSet;

/// Group of the labelled cell nearest to p_W within `radius_m`, or kNoGroup.
std::int32_t nearbyGroup(const mapping::OccupancyGrid2D& grid, const FrontierSet& f, const Eigen::Vector2d& p_W,
                         double radius_m) {
  const CellIndex c = grid.worldToCell(p_W);
  const int r = static_cast<int>(std::ceil(radius_m / grid.resolution()));
  std::int32_t best = FrontierSet::kNoGroup;
  double best_d2 = radius_m * radius_m;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const CellIndex q{c.col + dc, c.row + dr};
      const std::int32_t g = f.groupAt(q);
      if (g == FrontierSet::kNoGroup) continue;
      const double d2 = (grid.cellCenter(q) - p_W).squaredNorm();
      if (d2 <= best_d2) {
        best_d2 = d2;
        best = g;
      }
    }
  }
  return best;
}

}  // namespace

std::optional<FrontierCrossing> findFrontierCrossing(const TimedPath& path, const mapping::OccupancyGrid2D& grid,
                                                     const FrontierSet& frontiers,
                                                     const FrontierHorizonOptions& options,
                                                     const CrossingFilter& accept) {
  const auto ok = [&](const FrontierCrossing& x) { return !accept || accept(x); };
  if (path.empty() || grid.empty() || frontiers.width != grid.width() || frontiers.height != grid.height()) {
    return std::nullopt;
  }
  const auto& samples = path.samples();
  CellIndex last_cell{std::numeric_limits<int>::min(), 0};
  std::size_t last_known = 0;  // last sample in known space
  bool have_known = false;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector2d p = samples[i].p_W.head<2>();
    const CellIndex c = grid.worldToCell(p);
    const bool same_cell = c == last_cell;
    last_cell = c;
    const CellState st = grid.at(c);
    if (samples[i].s_m < options.min_crossing_arc_m) {
      if (st != CellState::kUnknown) {
        last_known = i;
        have_known = true;
      }
      continue;
    }
    if (same_cell && st != CellState::kUnknown) {
      last_known = i;
      have_known = true;
      continue;
    }
    const std::int32_t g = frontiers.groupAt(c);
    if (g != FrontierSet::kNoGroup) {
      const FrontierCrossing x{g, i, samples[i].t_s, samples[i].s_m, false};
      if (ok(x)) return x;
      if (st != CellState::kUnknown) {
        last_known = i;
        have_known = true;
      }
      continue;
    }
    if (st == CellState::kUnknown) {
      if (same_cell) continue;  // still in the same unknown cell: already looked around it
      const std::int32_t near = nearbyGroup(grid, frontiers, p, options.unknown_group_radius_m);
      if (near != FrontierSet::kNoGroup) {
        const std::size_t k = have_known ? last_known : i;
        const FrontierCrossing x{near, k, samples[k].t_s, samples[k].s_m, true};
        if (ok(x)) return x;
      }
      continue;  // a sensing gap (no frontier group around it)
    }
    last_known = i;
    have_known = true;
  }
  return std::nullopt;
}

const mapping::OccupancyGrid2D* currentGrid(const HorizonContext& context) noexcept {
  if (context.current_grid != nullptr) return context.current_grid;
  return context.map ? &context.map->grid() : nullptr;
}

const mapping::FrontierSet& frontiersFor(const HorizonContext& context, const mapping::OccupancyGrid2D& grid,
                                         mapping::FrontierSearch& search, mapping::FrontierSet& own) {
  if (context.frontiers && context.frontiers->width == grid.width() && context.frontiers->height == grid.height()) {
    return *context.frontiers;
  }
  search.find(grid, context.p_vehicle_W.head<2>(), own);
  return own;
}

}  // namespace aerobat::planning
