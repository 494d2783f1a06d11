#include "aerobat/mapping/stereo_reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace aerobat::mapping {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

cv::Mat wrap(const core::ImageU8& img) {
  // cv::Mat has no const view; the matchers only read their inputs.
  return {img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data()), img.stride()};
}

bool usable(const core::StereoFrame& f) {
  return !f.left.empty() && f.left.width == f.right.width && f.left.height == f.right.height && f.fx > 0.0 &&
         f.fy > 0.0 && f.baseline_m > 0.0 &&
         f.left.pixels.size() == static_cast<std::size_t>(f.left.width) * static_cast<std::size_t>(f.left.height) &&
         f.right.pixels.size() == f.left.pixels.size();
}

}  // namespace

const char* stereoMatcherName(StereoMatcher m) noexcept {
  switch (m) {
    case StereoMatcher::kBlockMatching: return "bm";
    case StereoMatcher::kSemiGlobal: return "sgbm";
  }
  return "unknown";
}

void StereoReconstructionOptions::validate() const {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("StereoReconstructionOptions: " + what);
  };
  if (num_disparities < 16 || num_disparities > 256 || num_disparities % 16 != 0) {
    fail("num_disparities must be a multiple of 16 in [16, 256]");
  }
  const int bs_min = matcher == StereoMatcher::kBlockMatching ? 5 : 1;
  if (block_size < bs_min || block_size > 255 || block_size % 2 == 0) fail("block_size must be odd, >= 5 for bm");
  if (uniqueness_ratio < 0 || uniqueness_ratio > 100) fail("uniqueness_ratio must be in [0, 100]");
  if (texture_threshold < 0) fail("texture_threshold must be >= 0");
  if (speckle_window < 0 || speckle_range < 0) fail("speckle_window and speckle_range must be >= 0");
  if (pixel_step < 1 || pixel_step > 16) fail("pixel_step must be in [1, 16]");
  if (!(min_depth_m > 0.0 && max_depth_m > min_depth_m)) fail("need 0 < min_depth_m < max_depth_m");
  if (!(voxel_leaf_m >= 0.01)) fail("voxel_leaf_m must be >= 0.01");
  if (voxel_min_points < 1) fail("voxel_min_points must be >= 1");
  if (!(disparity_sigma_px >= 0.0)) fail("disparity_sigma_px must be >= 0");
  if (!(free_ray_spacing_m > 0.0)) fail("free_ray_spacing_m must be > 0");
  if (!(slice_half_height_m > 0.0)) fail("slice_half_height_m must be > 0");
  if (!(ground_clearance_m >= 0.0) || !(ceiling_z_m >= 0.0)) fail("ground_clearance_m and ceiling_z_m must be >= 0");
}

struct StereoReconstruction::Impl {
  cv::Ptr<cv::StereoMatcher> matcher;
  cv::Mat disparity16;  // CV_16S, px × 16, rows of the matched band
  int row_first = 0;
  int row_last = 0;
  Cloud::Ptr near_cloud{new Cloud};
  Cloud filtered;
  pcl::VoxelGrid<pcl::PointXYZ> voxel_grid;

  /// One free-space ray per group of col_step image columns: to its nearest obstacle point
  /// in the slice (stopped short of it), or to max depth when it only saw farther points.
  struct FreeBin {
    double range = std::numeric_limits<double>::infinity();  ///< planar range of the nearest point
    Eigen::Vector2d nearest = Eigen::Vector2d::Zero();
    Eigen::Vector2d far_end = Eigen::Vector2d::Zero();
    bool has_far = false;
  };
  std::vector<FreeBin> bins;
  int col_step = 1;

  /// Match the row band of `frame` into disparity16; false when there is nothing to match.
  bool match(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW, const StereoReconstructionOptions& o);
  /// Reproject the disparities (eq. 2.4) into W, drop ground, ceiling and everything outside
  /// the slice, project onto the flight plane into near_cloud, and fill the free-space bins.
  void reprojectSlice(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW, const Eigen::Vector3d& p_CinW,
                      const StereoReconstructionOptions& o, StereoStats& stats);
  /// The free-space rays of the bins.
  void freeSpaceRays(const Eigen::Vector3d& p_CinW, double bf, const StereoReconstructionOptions& o,
                     std::vector<Eigen::Vector3d>& free_ends) const;
};

StereoReconstruction::StereoReconstruction(const StereoReconstructionOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  const StereoReconstructionOptions& o = options_;
  if (o.matcher == StereoMatcher::kBlockMatching) {
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(o.num_disparities, o.block_size);
    bm->setPreFilterCap(31);
    bm->setTextureThreshold(o.texture_threshold);
    bm->setUniquenessRatio(o.uniqueness_ratio);
    bm->setSpeckleWindowSize(o.speckle_window);
    bm->setSpeckleRange(o.speckle_range);
    bm->setDisp12MaxDiff(o.disp12_max_diff);
    impl_->matcher = bm;
  } else {
    const int area = o.block_size * o.block_size;
    cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, o.num_disparities, o.block_size, 8 * area, 32 * area,
                                                          o.disp12_max_diff, 31, o.uniqueness_ratio, o.speckle_window,
                                                          o.speckle_range, cv::StereoSGBM::MODE_SGBM_3WAY);
    impl_->matcher = sgbm;
  }
  const float leaf = static_cast<float>(o.voxel_leaf_m);
  impl_->voxel_grid.setLeafSize(leaf, leaf, leaf);
  impl_->voxel_grid.setMinimumPointsNumberPerVoxel(static_cast<unsigned>(o.voxel_min_points));
  impl_->near_cloud->reserve(20000);
}

StereoReconstruction::~StereoReconstruction() = default;
StereoReconstruction::StereoReconstruction(StereoReconstruction&&) noexcept = default;
StereoReconstruction& StereoReconstruction::operator=(StereoReconstruction&&) noexcept = default;

namespace {

/// Rows [first, last) whose pixels can see a point within ±h of the camera height at depth
/// ≥ z_min, padded by half a matching window. Height offset of the point of pixel (xn, yn) at
/// depth z: z · (R20 xn + R21 yn + R22); linear in xn, so the row's smallest |offset rate| is
/// at an image edge or zero where it changes sign.
void rowBand(const core::StereoFrame& f, const Eigen::Matrix3d& R_CtoW, const StereoReconstructionOptions& o,
             int& first, int& last) {
  const int h = f.left.height;
  if (!o.row_band) {
    first = 0;
    last = h;
    return;
  }
  const double limit = o.slice_half_height_m / o.min_depth_m;
  const double xn_lo = (-0.5 - f.cx) / f.fx;
  const double xn_hi = (f.left.width - 0.5 - f.cx) / f.fx;
  first = h;
  last = 0;
  for (int v = 0; v < h; ++v) {
    const double yn = (v - f.cy) / f.fy;
    const double base = R_CtoW(2, 1) * yn + R_CtoW(2, 2);
    const double a0 = base + R_CtoW(2, 0) * xn_lo;
    const double a1 = base + R_CtoW(2, 0) * xn_hi;
    const double rate = (a0 > 0.0) != (a1 > 0.0) ? 0.0 : std::min(std::abs(a0), std::abs(a1));
    if (rate <= limit) {
      first = std::min(first, v);
      last = std::max(last, v + 1);
    }
  }
  if (first >= last) {
    first = last = 0;
    return;
  }
  const int pad = o.block_size / 2 + 1;
  first = std::max(0, first - pad);
  last = std::min(h, last + pad);
}

}  // namespace

bool StereoReconstruction::Impl::match(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW,
                                       const StereoReconstructionOptions& o) {
  rowBand(frame, R_CtoW, o, row_first, row_last);
  // The matchers need a band taller than their window.
  if (row_last - row_first <= o.block_size || frame.left.width <= o.num_disparities + o.block_size) return false;
  const cv::Mat left = wrap(frame.left).rowRange(row_first, row_last);
  const cv::Mat right = wrap(frame.right).rowRange(row_first, row_last);
  matcher->compute(left, right, disparity16);
  return disparity16.type() == CV_16S;
}

bool StereoReconstruction::computeDisparity(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW,
                                            DisparityImage& out) {
  out.width = frame.left.width;
  out.height = frame.left.height;
  out.pixels.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(std::max(out.height, 0)), -1.0F);
  out.row_first = out.row_last = 0;
  if (!usable(frame) || !impl_->match(frame, R_CtoW, options_)) return false;
  out.row_first = impl_->row_first;
  out.row_last = impl_->row_last;
  for (int r = impl_->row_first; r < impl_->row_last; ++r) {
    const auto* d = impl_->disparity16.ptr<std::int16_t>(r - impl_->row_first);
    float* dst = out.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(out.width);
    for (int c = 0; c < out.width; ++c) dst[c] = d[c] > 0 ? static_cast<float>(d[c]) / 16.0F : -1.0F;
  }
  return true;
}

bool StereoReconstruction::rawCloud(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW,
                                    const Eigen::Vector3d& p_CinW, std::vector<Eigen::Vector3f>& points_W) {
  points_W.clear();
  if (!usable(frame) || !impl_->match(frame, R_CtoW, options_)) return false;
  const double bf = frame.baseline_m * frame.fx;
  const int step = options_.pixel_step;
  for (int r = impl_->row_first; r < impl_->row_last; r += step) {
    const auto* d = impl_->disparity16.ptr<std::int16_t>(r - impl_->row_first);
    const double yn = (r - frame.cy) / frame.fy;
    for (int c = 0; c < frame.left.width; c += step) {
      if (d[c] <= 0) continue;
      const double z = 16.0 * bf / d[c];
      const Eigen::Vector3d p_C(z * (c - frame.cx) / frame.fx, z * yn, z);
      points_W.push_back((R_CtoW * p_C + p_CinW).cast<float>());
    }
  }
  return true;
}

bool StereoReconstruction::process(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW,
                                   const Eigen::Vector3d& p_CinW, StereoCloud& out) {
  out.t_sample_ns = frame.header.t_sample_ns;
  out.origin_W = p_CinW;
  out.hits_W.clear();
  out.free_ends_W.clear();
  out.stats = StereoStats{};
  if (!usable(frame) || !impl_->match(frame, R_CtoW, options_)) return false;
  out.stats.matched_rows = impl_->row_last - impl_->row_first;
  impl_->reprojectSlice(frame, R_CtoW, p_CinW, options_, out.stats);

  // Down-sample (thesis: 0.3 m leaves); the centroids are the obstacle measurement.
  Impl& m = *impl_;
  if (!m.near_cloud->empty()) {
    m.voxel_grid.setInputCloud(m.near_cloud);
    m.voxel_grid.filter(m.filtered);
    out.hits_W.reserve(m.filtered.size());
    for (const pcl::PointXYZ& p : m.filtered.points) out.hits_W.emplace_back(p.x, p.y, p_CinW.z());
  }
  m.freeSpaceRays(p_CinW, frame.baseline_m * frame.fx, options_, out.free_ends_W);
  out.stats.hits = static_cast<int>(out.hits_W.size());
  out.stats.free_rays = static_cast<int>(out.free_ends_W.size());
  return true;
}

void StereoReconstruction::Impl::reprojectSlice(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW,
                                                const Eigen::Vector3d& p_CinW, const StereoReconstructionOptions& o,
                                                StereoStats& stats) {
  const double bf16 = 16.0 * frame.baseline_m * frame.fx;  // disparities are px × 16
  const double z_cam = p_CinW.z();
  const double z_floor = o.ground_clearance_m;
  const double z_ceiling =
      o.ceiling_z_m > 0.0 ? o.ceiling_z_m - o.ground_clearance_m : std::numeric_limits<double>::infinity();
  const auto keep = [&](double z_W) {
    return std::abs(z_W - z_cam) <= o.slice_half_height_m && z_W >= z_floor && z_W <= z_ceiling;
  };
  // Free-space bins: columns grouped so that neighbouring rays are free_ray_spacing_m apart at max depth.
  col_step = std::max(1, static_cast<int>(o.free_ray_spacing_m / o.max_depth_m * frame.fx));
  bins.assign(static_cast<std::size_t>((frame.left.width + col_step - 1) / col_step), FreeBin{});
  near_cloud->clear();
  const auto zc = static_cast<float>(z_cam);
  const Eigen::Vector2d o2 = p_CinW.head<2>();
  for (int r = row_first; r < row_last; r += o.pixel_step) {
    const auto* d = disparity16.ptr<std::int16_t>(r - row_first);
    const double yn = (r - frame.cy) / frame.fy;
    for (int c = 0; c < frame.left.width; c += o.pixel_step) {
      if (d[c] <= 0) continue;
      ++stats.valid_disparities;
      const double z = bf16 / d[c];  // thesis eq. 2.4
      if (z < o.min_depth_m) continue;
      const Eigen::Vector3d ray_C((c - frame.cx) / frame.fx, yn, 1.0);
      FreeBin& bin = bins[static_cast<std::size_t>(c / col_step)];
      // Too far to place the wall reliably: only what lies up to max_depth along the ray is free.
      const bool far = z > o.max_depth_m;
      const Eigen::Vector3d p_W = R_CtoW * ((far ? o.max_depth_m : z) * ray_C) + p_CinW;
      if (!keep(p_W.z())) continue;  // ground, ceiling, or outside the slice
      const Eigen::Vector2d q = p_W.head<2>();  // projected onto the flight plane
      if (far) {
        bin.far_end = q;
        bin.has_far = true;
        continue;
      }
      ++stats.in_slice;
      near_cloud->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), zc));
      const double range = (q - o2).norm();
      if (range < bin.range) {
        bin.range = range;
        bin.nearest = q;
      }
    }
  }
}

void StereoReconstruction::Impl::freeSpaceRays(const Eigen::Vector3d& p_CinW, double bf,
                                               const StereoReconstructionOptions& o,
                                               std::vector<Eigen::Vector3d>& free_ends) const {
  const Eigen::Vector2d o2 = p_CinW.head<2>();
  free_ends.reserve(bins.size());
  for (const FreeBin& bin : bins) {
    if (std::isfinite(bin.range)) {
      // Stop short of the nearest obstacle by its depth uncertainty σ_z = σ_d z² / (b f).
      const double keep = bin.range - o.disparity_sigma_px * bin.range * bin.range / bf;
      if (keep <= 0.0) continue;
      const Eigen::Vector2d end = o2 + (keep / bin.range) * (bin.nearest - o2);
      free_ends.emplace_back(end.x(), end.y(), p_CinW.z());
    } else if (bin.has_far) {
      free_ends.emplace_back(bin.far_end.x(), bin.far_end.y(), p_CinW.z());
    }
  }
}

std::string StereoReconstruction::describe() const {
  const StereoReconstructionOptions& o = options_;
  std::ostringstream s;
  s << "stereo: matcher " << stereoMatcherName(o.matcher) << ", num_disparities " << o.num_disparities
    << ", block_size " << o.block_size << ", pixel_step " << o.pixel_step << ", depth [" << o.min_depth_m << ", "
    << o.max_depth_m << "] m, voxel_leaf " << o.voxel_leaf_m << " m, slice +-" << o.slice_half_height_m << " m";
  return s.str();
}

}  // namespace aerobat::mapping
