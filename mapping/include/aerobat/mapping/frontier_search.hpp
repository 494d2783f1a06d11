#pragma once
/// \file frontier_search.hpp
/// Frontier search (thesis §6.3, Algorithm 2): a breadth-first flood fill from the vehicle's
/// cell over free cells; the free cells it reaches that touch an unknown cell are frontier
/// cells; frontier cells are grouped by 8-connected adjacency (touching groups merged) and
/// groups smaller than a threshold — gaps in the sensing rather than true frontiers — dropped.
///
/// Differences from the thesis' text, on purpose:
/// - Algorithm 2 pushes the neighbours of pos_init; the intent (and this code) pushes the
///   neighbours of pos.
/// - The thesis marks the unknown cells the fill reaches; we mark the free cells next to them.
///   Both lie on the same boundary, but a free frontier cell is known free space, so the
///   frontier midpoint (a mean of such cells) is a horizon point the transcription can reach
///   while unknown space counts as an obstacle (UnknownPolicy::kOccupied).
/// - The fill and the "touches unknown" test are 4-connected, so the fill never leaks
///   through a diagonal gap between two wall cells; grouping is 8-connected.
/// - Grouping is a connected-component labelling of the frontier cells, which gives exactly
///   the groups of the thesis' incremental add-or-merge loop, in O(cells).
///
/// Work is bounded: each cell is visited at most once by the fill and once by the grouping;
/// the search owns its scratch buffers and reuses them (no allocation once warmed up for a
/// grid size).
///
/// Thread safety: FrontierSearch is not thread-safe (scratch); a FrontierSet is a value.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::mapping {

struct FrontierSearchOptions {
  int min_cells = 10;                  ///< groups with fewer cells are dropped (plausible: 1 m of frontier at 0.1 m)
  double start_search_radius_m = 1.0;  ///< when the vehicle's cell is not free, start from the nearest free cell this close
};

/// One frontier (thesis: a "boundary").
struct FrontierGroup {
  std::vector<CellIndex> cells;
  Eigen::Vector2d mean_W = Eigen::Vector2d::Zero();  ///< mean of the cell centres (the thesis' midpoint), m
  CellIndex nearest_to_mean;  ///< the group's cell closest to mean_W (the mean of a curved frontier may lie off it)
  [[nodiscard]] std::size_t size() const noexcept { return cells.size(); }
};

/// The frontiers of one map, with a label per cell for O(1) "is this a frontier cell" tests.
struct FrontierSet {
  static constexpr std::int32_t kNoGroup = -1;

  std::vector<FrontierGroup> groups;  ///< in order of discovery by the fill (nearest first, roughly)
  /// Per cell (row-major like the grid): index into `groups`, or kNoGroup (also for cells of
  /// dropped small groups).
  std::vector<std::int32_t> labels;
  int width = 0;
  int height = 0;
  double resolution_m = 1.0;
  Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();
  std::optional<CellIndex> start;  ///< where the fill started (nothing when no free cell was near)
  std::size_t visited_cells = 0;   ///< free cells the fill reached

  [[nodiscard]] bool empty() const noexcept { return groups.empty(); }
  /// Group of a cell, or kNoGroup (also outside the grid).
  [[nodiscard]] std::int32_t groupAt(int col, int row) const noexcept {
    if (col < 0 || row < 0 || col >= width || row >= height) return kNoGroup;
    return labels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
  [[nodiscard]] std::int32_t groupAt(const CellIndex& c) const noexcept { return groupAt(c.col, c.row); }
};

class FrontierSearch {
 public:
  explicit FrontierSearch(const FrontierSearchOptions& options = {});

  /// Frontiers of `grid` reachable from the vehicle at p_vehicle_W (x, y). Fills `out`
  /// (buffers reused). Nothing is found when the grid has no free cell near the vehicle or no
  /// free cell of the reachable region touches unknown space.
  void find(const OccupancyGrid2D& grid, const Eigen::Vector2d& p_vehicle_W, FrontierSet& out);
  [[nodiscard]] FrontierSet find(const OccupancyGrid2D& grid, const Eigen::Vector2d& p_vehicle_W) {
    FrontierSet s;
    find(grid, p_vehicle_W, s);
    return s;
  }

  [[nodiscard]] const FrontierSearchOptions& options() const noexcept { return options_; }

 private:
  [[nodiscard]] std::optional<CellIndex> startCell(const OccupancyGrid2D& grid, const Eigen::Vector2d& p_W) const;
  void floodFill(const OccupancyGrid2D& grid, const CellIndex& start, FrontierSet& out);
  void group(const OccupancyGrid2D& grid, FrontierSet& out);

  FrontierSearchOptions options_;
  std::vector<std::uint8_t> visited_;    // per cell: 1 reached by the fill
  std::vector<std::uint8_t> frontier_;   // per cell: 1 frontier cell, 2 already grouped
  std::vector<std::uint32_t> queue_;     // fill / grouping queue (flat indices)
  std::vector<std::uint32_t> frontier_cells_;  // frontier cells in discovery order
};

}  // namespace aerobat::mapping
