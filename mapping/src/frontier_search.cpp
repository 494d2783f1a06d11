#include "aerobat/mapping/frontier_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace aerobat::mapping {
namespace {

constexpr std::uint8_t kFrontier = 1;
constexpr std::uint8_t kGrouped = 2;

}  // namespace

FrontierSearch::FrontierSearch(const FrontierSearchOptions& options) : options_(options) {}

std::optional<CellIndex> FrontierSearch::startCell(const OccupancyGrid2D& grid, const Eigen::Vector2d& p_W) const {
  const CellIndex c = grid.worldToCell(p_W);
  if (grid.at(c) == CellState::kFree) return c;
  // Thesis: "the cell closest to the system's current state is set as the initial pixel" —
  // the vehicle's own cell may be unknown (start-up) or occupied (map noise).
  const int r = static_cast<int>(std::ceil(options_.start_search_radius_m / grid.resolution()));
  std::optional<CellIndex> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const double max_d2 = options_.start_search_radius_m * options_.start_search_radius_m;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const CellIndex q{c.col + dc, c.row + dr};
      if (grid.at(q) != CellState::kFree) continue;
      const double d2 = (grid.cellCenter(q) - p_W).squaredNorm();
      if (d2 <= max_d2 && d2 < best_d2) {
        best_d2 = d2;
        best = q;
      }
    }
  }
  return best;
}

void FrontierSearch::find(const OccupancyGrid2D& grid, const Eigen::Vector2d& p_vehicle_W, FrontierSet& out) {
  out.groups.clear();
  out.width = grid.width();
  out.height = grid.height();
  out.resolution_m = grid.resolution();
  out.origin_W = grid.origin();
  out.labels.assign(grid.cells().size(), FrontierSet::kNoGroup);
  out.visited_cells = 0;
  out.start = grid.empty() ? std::nullopt : startCell(grid, p_vehicle_W);
  if (!out.start) return;
  floodFill(grid, *out.start, out);
  group(grid, out);
}

void FrontierSearch::floodFill(const OccupancyGrid2D& grid, const CellIndex& start, FrontierSet& out) {
  const std::size_t n = grid.cells().size();
  visited_.assign(n, 0);
  frontier_.assign(n, 0);
  queue_.clear();
  queue_.reserve(n);
  frontier_cells_.clear();
  const std::span<const CellState> cells = grid.cells();
  const int w = grid.width();
  const int h = grid.height();

  const auto s = static_cast<std::uint32_t>(grid.index(start.col, start.row));
  visited_[s] = 1;
  queue_.push_back(s);
  static constexpr int kDc[4] = {1, -1, 0, 0};
  static constexpr int kDr[4] = {0, 0, 1, -1};
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const std::uint32_t i = queue_[head];
    const int col = static_cast<int>(i % static_cast<std::uint32_t>(w));
    const int row = static_cast<int>(i / static_cast<std::uint32_t>(w));
    bool touches_unknown = false;
    for (int k = 0; k < 4; ++k) {
      const int c = col + kDc[k];
      const int r = row + kDr[k];
      if (c < 0 || r < 0 || c >= w || r >= h) continue;  // the map edge is a wall
      const auto j = static_cast<std::uint32_t>(grid.index(c, r));
      const CellState st = cells[j];
      if (st == CellState::kUnknown) {
        touches_unknown = true;
      } else if (st == CellState::kFree && visited_[j] == 0) {
        visited_[j] = 1;
        queue_.push_back(j);
      }
    }
    if (touches_unknown) {
      frontier_[i] = kFrontier;
      frontier_cells_.push_back(i);
    }
  }
  out.visited_cells = queue_.size();
}

void FrontierSearch::group(const OccupancyGrid2D& grid, FrontierSet& out) {
  const int w = grid.width();
  const int h = grid.height();
  for (const std::uint32_t seed : frontier_cells_) {
    if (frontier_[seed] != kFrontier) continue;
    // Connected component of frontier cells (8-connected) containing `seed`.
    queue_.clear();
    queue_.push_back(seed);
    frontier_[seed] = kGrouped;
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const std::uint32_t i = queue_[head];
      const int col = static_cast<int>(i % static_cast<std::uint32_t>(w));
      const int row = static_cast<int>(i / static_cast<std::uint32_t>(w));
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int c = col + dc;
          const int r = row + dr;
          if ((dc == 0 && dr == 0) || c < 0 || r < 0 || c >= w || r >= h) continue;
          const auto j = static_cast<std::uint32_t>(grid.index(c, r));
          if (frontier_[j] != kFrontier) continue;
          frontier_[j] = kGrouped;
          queue_.push_back(j);
        }
      }
    }
    if (queue_.size() < static_cast<std::size_t>(std::max(options_.min_cells, 1))) continue;  // a sensing gap

    FrontierGroup g;
    g.cells.reserve(queue_.size());
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    const auto label = static_cast<std::int32_t>(out.groups.size());
    for (const std::uint32_t i : queue_) {
      const CellIndex c{static_cast<int>(i % static_cast<std::uint32_t>(w)),
                        static_cast<int>(i / static_cast<std::uint32_t>(w))};
      g.cells.push_back(c);
      sum += grid.cellCenter(c);
      out.labels[i] = label;
    }
    g.mean_W = sum / static_cast<double>(g.cells.size());
    double best = std::numeric_limits<double>::infinity();
    for (const CellIndex& c : g.cells) {
      const double d2 = (grid.cellCenter(c) - g.mean_W).squaredNorm();
      if (d2 < best) {
        best = d2;
        g.nearest_to_mean = c;
      }
    }
    out.groups.push_back(std::move(g));
  }
}

}  // namespace aerobat::mapping
