#pragma once
/// \file occupancy_grid.hpp
/// 2D occupancy grid of three-state cells (unknown / free / occupied), the map the planner
/// works on (thesis §6.2–6.3: the 2.5D world is planned on an x-y slice).
///
/// Layout (ROS map_server convention for `origin`): cell (col, row) covers
///   x in [origin.x + col * res, origin.x + (col + 1) * res),
///   y in [origin.y + row * res, origin.y + (row + 1) * res),
/// so `origin` is the world position of the outer corner of cell (0, 0) and row 0 is the
/// bottom row (smallest y). Cells are stored row-major: index = row * width + col. Images
/// (PGM) have row 0 at the top; pass RowOrder::kTopDown when converting from one.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace aerobat::mapping {

enum class CellState : std::uint8_t {
  kUnknown = 0,
  kFree = 1,
  kOccupied = 2,
};

/// Row order of an external buffer.
enum class RowOrder : std::uint8_t {
  kBottomUp,  ///< first row of the buffer is the bottom row (smallest y) — our storage order
  kTopDown,   ///< first row of the buffer is the top row (image order, e.g. a PGM file)
};

struct CellIndex {
  int col = 0;
  int row = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

/// A value type: const methods are safe from any thread; set() needs exclusive access.
class OccupancyGrid2D {
 public:
  /// An empty 0×0 grid (no cells); a placeholder before the first map arrives.
  OccupancyGrid2D() = default;
  /// A width × height grid of `fill`. Throws std::invalid_argument for a non-positive size
  /// or resolution.
  OccupancyGrid2D(int width, int height, double resolution_m, const Eigen::Vector2d& origin_W,
                  CellState fill = CellState::kUnknown);

  /// A fully known grid from a flat buffer of occupied flags (non-zero = occupied, zero = free),
  /// width * height entries in `order`. Throws std::invalid_argument on a size mismatch.
  static OccupancyGrid2D fromOccupancy(int width, int height, double resolution_m, const Eigen::Vector2d& origin_W,
                                       std::span<const std::uint8_t> occupied, RowOrder order = RowOrder::kBottomUp);
  /// A grid from a flat buffer of cell states (values of CellState), width * height entries.
  static OccupancyGrid2D fromCells(int width, int height, double resolution_m, const Eigen::Vector2d& origin_W,
                                   std::span<const CellState> cells, RowOrder order = RowOrder::kBottomUp);

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_m_; }  ///< m per cell
  [[nodiscard]] const Eigen::Vector2d& origin() const noexcept { return origin_W_; }
  [[nodiscard]] bool empty() const noexcept { return cells_.empty(); }
  /// World extent [min corner, max corner] in W, m.
  [[nodiscard]] Eigen::Vector2d minCorner() const noexcept { return origin_W_; }
  [[nodiscard]] Eigen::Vector2d maxCorner() const noexcept {
    return origin_W_ + resolution_m_ * Eigen::Vector2d(width_, height_);
  }

  [[nodiscard]] bool contains(int col, int row) const noexcept {
    return col >= 0 && row >= 0 && col < width_ && row < height_;
  }
  [[nodiscard]] bool contains(const CellIndex& c) const noexcept { return contains(c.col, c.row); }
  /// State of a cell; cells outside the grid read as occupied (planning treats the map edge
  /// as a wall).
  [[nodiscard]] CellState at(int col, int row) const noexcept {
    return contains(col, row) ? cells_[index(col, row)] : CellState::kOccupied;
  }
  [[nodiscard]] CellState at(const CellIndex& c) const noexcept { return at(c.col, c.row); }
  /// Set a cell; precondition contains(col, row).
  void set(int col, int row, CellState s) noexcept { cells_[index(col, row)] = s; }
  void set(const CellIndex& c, CellState s) noexcept { set(c.col, c.row, s); }

  /// Cell holding the world point (floor); may lie outside the grid (check contains()).
  [[nodiscard]] CellIndex worldToCell(const Eigen::Vector2d& p_W) const noexcept;
  /// Cell holding the point if it is inside the grid.
  [[nodiscard]] std::optional<CellIndex> worldToCellChecked(const Eigen::Vector2d& p_W) const noexcept;
  /// World position of a cell's centre.
  [[nodiscard]] Eigen::Vector2d cellCenter(int col, int row) const noexcept {
    return origin_W_ + resolution_m_ * Eigen::Vector2d(col + 0.5, row + 0.5);
  }
  [[nodiscard]] Eigen::Vector2d cellCenter(const CellIndex& c) const noexcept { return cellCenter(c.col, c.row); }

  /// Row-major cells, row 0 = bottom.
  [[nodiscard]] std::span<const CellState> cells() const noexcept { return cells_; }
  [[nodiscard]] std::size_t count(CellState s) const noexcept;

  [[nodiscard]] std::size_t index(int col, int row) const noexcept {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(col);
  }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 1.0;
  Eigen::Vector2d origin_W_ = Eigen::Vector2d::Zero();
  std::vector<CellState> cells_;
};

}  // namespace aerobat::mapping
