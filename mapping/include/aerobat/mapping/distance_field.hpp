#pragma once
/// \file distance_field.hpp
/// Signed Euclidean distance (m) to the nearest obstacle of an OccupancyGrid2D: positive in
/// free space, negative inside obstacles, zero on the boundary between a free and an obstacle
/// cell. It is the d(x) of the obstacle constraint d(x) >= r (thesis eq. 4.1) and the
/// clearance test of the RRT (§4.1).
///
/// Built with cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE: exact Euclidean) on the free
/// mask and on the obstacle mask; sampled smoothly (C1) by ceres::BiCubicInterpolator over the
/// cell-centre values, so value and gradient work with ceres::Jet for the transcription.
///
/// Conventions:
/// - Cell-centre value: free cell = (distance from its centre to the nearest obstacle cell
///   centre − res/2); obstacle cell = −(distance to the nearest free cell centre − res/2). On a
///   wall aligned with the grid this is the exact distance to the wall face; elsewhere it is
///   within half a cell of the distance to the obstacle cells' boundary.
/// - Unknown cells follow UnknownPolicy (chosen per map by the caller, see below).
/// - The map edge is a wall: the grid is padded with obstacle cells, so free cells next to the
///   edge have a small clearance, and points outside the grid get a negative distance that
///   keeps decreasing (linearly, 1 m per m) with the distance from the grid.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include <ceres/cubic_interpolation.h>
#include <Eigen/Core>

#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::mapping {

/// How unknown cells count when building the field.
enum class UnknownPolicy : std::uint8_t {
  kFree,      ///< unknown = free: the thesis' time-horizon method plans through unseen space
  kOccupied,  ///< unknown = obstacle: frontier methods keep trajectories in known free space
};

/// Immutable after construction: every const method may be called from any thread at once.
/// Construction may run on any thread (it uses per-thread scratch buffers; note that
/// cv::distanceTransform may use OpenCV's worker pool unless the app calls
/// cv::setNumThreads). Move-only (the interpolator refers to the owned grid).
class DistanceField2D {
 public:
  /// Obstacle cells of padding around the grid (≥ 2 so the bicubic stencil at the edge
  /// still sees the wall the edge stands for).
  static constexpr int kPadCells = 3;

  /// Compute the field of `grid` (non-empty). O(cells) (cost: docs/benchmarks.md, modules).
  DistanceField2D(const OccupancyGrid2D& grid, UnknownPolicy policy);

  DistanceField2D(const DistanceField2D&) = delete;
  DistanceField2D& operator=(const DistanceField2D&) = delete;
  DistanceField2D(DistanceField2D&&) noexcept = default;
  DistanceField2D& operator=(DistanceField2D&&) noexcept = default;
  ~DistanceField2D() = default;

  /// Signed distance (m) at world point (x, y). T is double or ceres::Jet (autodiff: the
  /// derivative is the bicubic interpolant's, plus the outward slope outside the grid).
  /// A NaN coordinate yields NaN (which fails every `d >= r` test).
  template <typename T>
  void evaluate(const T& x, const T& y, T* d) const {
    using std::sqrt;
    T c = (x - T(origin_x_)) * T(inv_resolution_) - T(0.5);  // continuous column of cell centres
    T r = (y - T(origin_y_)) * T(inv_resolution_) - T(0.5);
    if (!std::isfinite(scalar(c)) || !std::isfinite(scalar(r))) {
      *d = T(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    T out_c(0.0);
    T out_r(0.0);
    bool outside = false;
    clampAxis(c, col_lo_, col_hi_, out_c, outside);
    clampAxis(r, row_lo_, row_hi_, out_r, outside);
    interpolator_->Evaluate(r, c, d);
    if (outside) *d -= T(resolution_m_) * sqrt(out_c * out_c + out_r * out_r);
  }

  /// Signed distance (m) at a world point.
  [[nodiscard]] double distance(double x, double y) const {
    double d = 0.0;
    evaluate(x, y, &d);
    return d;
  }
  [[nodiscard]] double distance(const Eigen::Vector2d& p_W) const { return distance(p_W.x(), p_W.y()); }
  /// Signed distance and its gradient (∂d/∂x, ∂d/∂y), unit-less; points away from obstacles.
  double distanceAndGradient(const Eigen::Vector2d& p_W, Eigen::Vector2d* grad) const;
  [[nodiscard]] Eigen::Vector2d gradient(const Eigen::Vector2d& p_W) const {
    Eigen::Vector2d g;
    (void)distanceAndGradient(p_W, &g);
    return g;
  }

  /// Value at a cell centre (exactly what the interpolant passes through). The padding
  /// ring (−kPadCells ≤ col < width + kPadCells, same for rows) is addressable.
  [[nodiscard]] double cellValue(int col, int row) const noexcept;

  [[nodiscard]] UnknownPolicy unknownPolicy() const noexcept { return policy_; }
  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_m_; }
  /// World extent of the underlying grid (without padding), m.
  [[nodiscard]] Eigen::Vector2d minCorner() const noexcept { return {origin_x_, origin_y_}; }
  [[nodiscard]] Eigen::Vector2d maxCorner() const noexcept {
    return {origin_x_ + resolution_m_ * width_, origin_y_ + resolution_m_ * height_};
  }
  /// Largest value in the field (m): the clearance of the most open point.
  [[nodiscard]] double maxDistance() const noexcept { return max_distance_m_; }

 private:
  using Grid = ceres::Grid2D<float, 1>;
  using Interpolator = ceres::BiCubicInterpolator<Grid>;

  static double scalar(double v) noexcept { return v; }
  template <typename J>
  static double scalar(const J& jet) noexcept {
    return jet.a;
  }
  /// Clamp one continuous cell coordinate into the stored range, recording how far outside
  /// it was (in cells).
  template <typename T>
  static void clampAxis(T& v, double lo, double hi, T& out, bool& outside) {
    if (v < T(lo)) {
      out = T(lo) - v;
      v = T(lo);
      outside = true;
    } else if (v > T(hi)) {
      out = v - T(hi);
      v = T(hi);
      outside = true;
    }
  }

  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 1.0;
  double inv_resolution_ = 1.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double col_lo_ = 0.0, col_hi_ = 0.0, row_lo_ = 0.0, row_hi_ = 0.0;  // stored range, cells
  double max_distance_m_ = 0.0;
  UnknownPolicy policy_ = UnknownPolicy::kFree;
  // (height + 2 pad) × (width + 2 pad), row-major, m. float: µm precision is plenty and it
  // halves the memory a build touches (page faults dominate the build time otherwise).
  std::unique_ptr<float[]> values_;
  std::unique_ptr<const Grid> grid_;
  std::unique_ptr<const Interpolator> interpolator_;
};

}  // namespace aerobat::mapping
