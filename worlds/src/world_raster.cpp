#include "world_raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace aerobat::worlds {
namespace {

constexpr double kMargin_m = 1.0;  ///< rock around the layout

void paint(const OrientedRect& r, std::uint8_t value, const Eigen::Vector2d& shift, double res, int width, int height,
           std::vector<std::uint8_t>& occ) {
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const auto& c : r.corners()) {
    const Eigen::Vector2d p = c + shift;
    lo_x = std::min(lo_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_x = std::max(hi_x, p.x());
    hi_y = std::max(hi_y, p.y());
  }
  OrientedRect moved = r;
  moved.center_W += shift;
  const int i0 = std::max(0, static_cast<int>(std::floor(lo_x / res)));
  const int i1 = std::min(width - 1, static_cast<int>(std::ceil(hi_x / res)));
  const int j0 = std::max(0, static_cast<int>(std::floor(lo_y / res)));
  const int j1 = std::min(height - 1, static_cast<int>(std::ceil(hi_y / res)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (moved.contains(Eigen::Vector2d((i + 0.5) * res, (j + 0.5) * res))) {
        occ[static_cast<std::size_t>(j) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)] = value;
      }
    }
  }
}

}  // namespace

RasterResult rasterise(const std::vector<LayoutShape>& shapes, const std::vector<PathPiece>& path,
                       const GeneratorOptions& o) {
  const double res = o.resolution_m;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& s : shapes) {
    if (s.fill) continue;
    for (const auto& c : s.rect.corners()) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  }
  RasterResult r;
  r.shift_W = ((Eigen::Vector2d::Constant(kMargin_m) - lo) / res).array().round().matrix() * res;
  r.width = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * kMargin_m) / res));
  r.height = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * kMargin_m) / res));
  r.occupied.assign(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height), 1);
  for (const auto& s : shapes) {
    if (!s.fill) paint(s.rect, 0, r.shift_W, res, r.width, r.height, r.occupied);
  }
  for (const auto& s : shapes) {
    if (s.fill) paint(s.rect, 1, r.shift_W, res, r.width, r.height, r.occupied);
  }

  // Distance (in cells, centre to centre) from every free cell to the nearest occupied one.
  cv::Mat free_mask(r.height, r.width, CV_8UC1);
  for (int j = 0; j < r.height; ++j) {
    for (int i = 0; i < r.width; ++i) {
      free_mask.at<std::uint8_t>(j, i) =
          r.occupied[static_cast<std::size_t>(j) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(i)] ? 0 : 255;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  // A point in a cell lies within half a diagonal of its centre, and the occupied cell's
  // boundary half a cell before its centre: subtract both for a lower bound.
  const double slack = res * (0.5 + std::sqrt(0.5));
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const auto& s : samplePath(path, 0.5 * res)) {
    const Eigen::Vector2d p = s.p_W + r.shift_W;
    const int i = static_cast<int>(std::floor(p.x() / res));
    const int j = static_cast<int>(std::floor(p.y() / res));
    if (i < 0 || j < 0 || i >= r.width || j >= r.height) {
      r.min_clearance_m = -1.0;
      break;
    }
    r.min_clearance_m = std::min(r.min_clearance_m, dist.at<float>(j, i) * res - slack);
  }
  return r;
}

}  // namespace aerobat::worlds
