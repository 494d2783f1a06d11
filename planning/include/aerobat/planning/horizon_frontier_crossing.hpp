#pragma once
/// \file horizon_frontier_crossing.hpp
/// Where a time-parametrised path first crosses a frontier of the current map (thesis
/// Algorithm 3's DETECT_INTERSECTIONS): the first path sample that enters a cell of a
/// frontier group, or that enters unknown space next to one. Shared by both frontier
/// selectors.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>

#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"
#include "aerobat/planning/horizon_frontier_options.hpp"
#include "aerobat/planning/horizon_selector.hpp"
#include "aerobat/planning/path_timed.hpp"

namespace aerobat::planning {

struct FrontierCrossing {
  std::int32_t group = mapping::FrontierSet::kNoGroup;  ///< index into FrontierSet::groups
  /// Path sample of the crossing: the first one in a frontier cell, or — when the path stepped
  /// from known space straight into unknown space — the last one before it, so that it always
  /// lies in known space.
  std::size_t sample = 0;
  double t_s = 0.0;  ///< time of that sample along the path
  double s_m = 0.0;  ///< arc length of that sample
  bool via_unknown = false;  ///< found by entering unknown space (see above)
};

/// First frontier crossing of `path` in `grid` (the current map) with its frontiers
/// (computed on the same grid: same size), skipping the first options.min_crossing_arc_m.
/// Nothing when the path never enters a frontier cell or unknown space next to a group.
/// `accept` (optional) vets each candidate crossing; a rejected one is passed over and the
/// walk goes on (e.g. a group whose midpoint lies behind the vehicle).
using CrossingFilter = std::function<bool(const FrontierCrossing&)>;
[[nodiscard]] std::optional<FrontierCrossing> findFrontierCrossing(const TimedPath& path,
                                                                   const mapping::OccupancyGrid2D& grid,
                                                                   const mapping::FrontierSet& frontiers,
                                                                   const FrontierHorizonOptions& options,
                                                                   const CrossingFilter& accept = {});

/// The current map of a context: current_grid, else the grid of map, else null.
[[nodiscard]] const mapping::OccupancyGrid2D* currentGrid(const HorizonContext& context) noexcept;

/// The frontiers of `grid` to use: context.frontiers when given for a grid of that size, else
/// a search from the vehicle's position into `own`.
const mapping::FrontierSet& frontiersFor(const HorizonContext& context, const mapping::OccupancyGrid2D& grid,
                                         mapping::FrontierSearch& search, mapping::FrontierSet& own);

}  // namespace aerobat::planning
