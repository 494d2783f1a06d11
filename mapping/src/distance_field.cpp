#include "aerobat/mapping/distance_field.hpp"

#include <algorithm>
#include <stdexcept>

#include <ceres/jet.h>
#include <opencv2/imgproc.hpp>

namespace aerobat::mapping {

namespace {

/// Fill `mask` (reallocated only when the size changes): 255 where the padded cell is an
/// obstacle under `policy`, 0 elsewhere.
void obstacleMask(const OccupancyGrid2D& grid, UnknownPolicy policy, int pad, cv::Mat& mask) {
  mask.create(grid.height() + 2 * pad, grid.width() + 2 * pad, CV_8UC1);
  mask.setTo(cv::Scalar(255));
  for (int r = 0; r < grid.height(); ++r) {
    auto* line = mask.ptr<std::uint8_t>(r + pad) + pad;
    for (int c = 0; c < grid.width(); ++c) {
      const CellState s = grid.at(c, r);
      const bool obstacle = s == CellState::kOccupied || (s == CellState::kUnknown && policy == UnknownPolicy::kOccupied);
      line[c] = obstacle ? 255 : 0;
    }
  }
}

/// Per-thread scratch kept between builds: fresh pages cost more than the distance
/// transforms themselves on this kind of machine (page faults). Only the field's own
/// storage is allocated per build.
struct Scratch {
  cv::Mat mask;
  cv::Mat to_free;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

DistanceField2D::DistanceField2D(const OccupancyGrid2D& grid, UnknownPolicy policy)
    : width_(grid.width()),
      height_(grid.height()),
      resolution_m_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()),
      origin_x_(grid.origin().x()),
      origin_y_(grid.origin().y()),
      policy_(policy) {
  if (grid.empty()) throw std::invalid_argument("DistanceField2D: the occupancy grid is empty");
  constexpr int p = kPadCells;
  const int rows = height_ + 2 * p;
  const int cols = width_ + 2 * p;

  Scratch& tmp = scratch();
  cv::Mat& mask = tmp.mask;
  obstacleMask(grid, policy, p, mask);
  // distanceTransform measures, for every non-zero pixel, the distance to the nearest zero
  // pixel (centre to centre, in cells). Depth of obstacle cells first (into a temporary),
  // then the mask is inverted in place and the free cells' clearance is written straight
  // into the field's storage (a matching cv::Mat output is not reallocated).
  cv::Mat& to_free = tmp.to_free;
  cv::distanceTransform(mask, to_free, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::bitwise_not(mask, mask);  // now non-zero = free
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  values_ = std::unique_ptr<float[]>(new float[n]);  // no zero fill: every entry is written below
  cv::Mat field(rows, cols, CV_32F, values_.get());
  cv::distanceTransform(mask, field, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  CV_Assert(field.data == reinterpret_cast<uchar*>(values_.get()));

  // With no free cell at all, to_free holds OpenCV's "infinity"; cap depths at the map size.
  const float depth_cap = static_cast<float>(rows + cols);
  const auto res = static_cast<float>(resolution_m_);
  float max_value = -depth_cap * res;
  for (int r = 0; r < rows; ++r) {
    const auto* free_cell = mask.ptr<std::uint8_t>(r);
    const auto* depth = to_free.ptr<float>(r);
    auto* out = field.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      out[c] = free_cell[c] != 0 ? (out[c] - 0.5F) * res : -(std::min(depth[c], depth_cap) - 0.5F) * res;
      max_value = std::max(max_value, out[c]);
    }
  }
  max_distance_m_ = max_value;
  grid_ = std::make_unique<const Grid>(values_.get(), -p, height_ + p, -p, width_ + p);
  interpolator_ = std::make_unique<const Interpolator>(*grid_);
  col_lo_ = -p;
  row_lo_ = -p;
  col_hi_ = width_ + p - 1;
  row_hi_ = height_ + p - 1;
}

double DistanceField2D::distanceAndGradient(const Eigen::Vector2d& p_W, Eigen::Vector2d* grad) const {
  using Jet = ceres::Jet<double, 2>;
  const Jet x(p_W.x(), 0);
  const Jet y(p_W.y(), 1);
  Jet d;
  evaluate(x, y, &d);
  if (grad != nullptr) *grad = d.v;
  return d.a;
}

double DistanceField2D::cellValue(int col, int row) const noexcept {
  constexpr int p = kPadCells;
  const int c = std::clamp(col, -p, width_ + p - 1) + p;
  const int r = std::clamp(row, -p, height_ + p - 1) + p;
  return values_[static_cast<std::size_t>(r) * static_cast<std::size_t>(width_ + 2 * p) + static_cast<std::size_t>(c)];
}

}  // namespace aerobat::mapping
