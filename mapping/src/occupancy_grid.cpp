#include "aerobat/mapping/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aerobat::mapping {

namespace {

void checkShape(int width, int height, double resolution_m) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("OccupancyGrid2D: size must be positive, got " + std::to_string(width) + " x " +
                                std::to_string(height));
  }
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("OccupancyGrid2D: resolution must be a positive number of metres, got " +
                                std::to_string(resolution_m));
  }
}

void checkBufferSize(int width, int height, std::size_t size) {
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (size != expected) {
    throw std::invalid_argument("OccupancyGrid2D: buffer has " + std::to_string(size) + " cells, expected " +
                                std::to_string(width) + " x " + std::to_string(height) + " = " +
                                std::to_string(expected));
  }
}

/// Copy `src` rows into `grid`, flipping them when the buffer is in image order.
template <typename T, typename Convert>
void copyRows(OccupancyGrid2D& grid, std::span<const T> src, RowOrder order, Convert convert) {
  const int w = grid.width();
  const int h = grid.height();
  for (int r = 0; r < h; ++r) {
    const int src_row = order == RowOrder::kBottomUp ? r : h - 1 - r;
    const T* line = src.data() + static_cast<std::size_t>(src_row) * static_cast<std::size_t>(w);
    for (int c = 0; c < w; ++c) grid.set(c, r, convert(line[c]));
  }
}

}  // namespace

OccupancyGrid2D::OccupancyGrid2D(int width, int height, double resolution_m, const Eigen::Vector2d& origin_W,
                                 CellState fill)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_W_(origin_W) {
  checkShape(width, height, resolution_m);
  if (!origin_W.allFinite()) throw std::invalid_argument("OccupancyGrid2D: origin must be finite");
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

OccupancyGrid2D OccupancyGrid2D::fromOccupancy(int width, int height, double resolution_m,
                                               const Eigen::Vector2d& origin_W,
                                               std::span<const std::uint8_t> occupied, RowOrder order) {
  OccupancyGrid2D grid(width, height, resolution_m, origin_W, CellState::kFree);
  checkBufferSize(width, height, occupied.size());
  copyRows(grid, occupied, order, [](std::uint8_t v) { return v != 0 ? CellState::kOccupied : CellState::kFree; });
  return grid;
}

OccupancyGrid2D OccupancyGrid2D::fromCells(int width, int height, double resolution_m, const Eigen::Vector2d& origin_W,
                                           std::span<const CellState> cells, RowOrder order) {
  OccupancyGrid2D grid(width, height, resolution_m, origin_W, CellState::kUnknown);
  checkBufferSize(width, height, cells.size());
  for (const CellState s : cells) {
    if (s != CellState::kUnknown && s != CellState::kFree && s != CellState::kOccupied) {
      throw std::invalid_argument("OccupancyGrid2D: cell value " + std::to_string(static_cast<int>(s)) +
                                  " is not a CellState (0 unknown, 1 free, 2 occupied)");
    }
  }
  copyRows(grid, cells, order, [](CellState s) { return s; });
  return grid;
}

CellIndex OccupancyGrid2D::worldToCell(const Eigen::Vector2d& p_W) const noexcept {
  const Eigen::Vector2d q = (p_W - origin_W_) / resolution_m_;
  if (!q.allFinite()) return {-1, -1};  // NaN or infinite input: outside every grid
  // Clamp before the cast so far-away points cannot overflow int.
  constexpr double kLimit = 1e9;
  return {static_cast<int>(std::floor(std::clamp(q.x(), -kLimit, kLimit))),
          static_cast<int>(std::floor(std::clamp(q.y(), -kLimit, kLimit)))};
}

std::optional<CellIndex> OccupancyGrid2D::worldToCellChecked(const Eigen::Vector2d& p_W) const noexcept {
  const CellIndex c = worldToCell(p_W);
  if (!contains(c)) return std::nullopt;
  return c;
}

std::size_t OccupancyGrid2D::count(CellState s) const noexcept {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

}  // namespace aerobat::mapping
