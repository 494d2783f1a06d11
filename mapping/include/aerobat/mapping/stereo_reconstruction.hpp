#pragma once
/// \file stereo_reconstruction.hpp
/// Stereo mapping front end (thesis §2.6, §6.2): a rectified pair → OpenCV block-matching
/// disparity → 3D points by z = b f / d (thesis eq. 2.4) → a PCL cloud in W (with the camera
/// pose the caller passes: the truth now, the estimate later) → ground and ceiling removal and
/// the slice around the camera height → projection onto the flight plane → pcl::VoxelGrid
/// down-sampling → a planar measurement that resembles a LIDAR scan (StereoCloud: obstacle
/// points and free-space rays from the camera), inserted into the OctoMap by
/// OctomapMapper::insertStereoCloud.
///
/// Order of the filters: the thesis down-samples first (0.3 m leaves) and then removes the
/// ground and slices. We remove and slice while reprojecting (a comparison per point, no
/// extra cloud) and down-sample the projected slice: the voxel centroid of a 0.3 m column is
/// the count-weighted mean of the per-layer centroids the thesis' order would project onto the
/// same column, so the measurement is the same up to duplicate points, and the voxel grid sees
/// only the slice's points (docs/benchmarks.md, costs quoted in code comments).
///
/// Rows: only image rows that can see a point of the slice at depth ≥ min_depth_m are matched
/// (a band around the horizon row for a level camera; computed from R_CtoW in general), and
/// pixel_step subsamples rows and columns of the disparity image for the reprojection.
///
/// OpenCV and PCL stay in the .cpp. Note cv::StereoBM/SGBM may use OpenCV's worker pool; the
/// app decides with cv::setNumThreads.
///
/// Thread safety: not thread-safe (owns the matcher and scratch buffers); one owner calls it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::mapping {

enum class StereoMatcher : std::uint8_t {
  kBlockMatching,  ///< cv::StereoBM ("bm"): the thesis' stereo_image_proc default
  kSemiGlobal,     ///< cv::StereoSGBM ("sgbm", MODE_SGBM_3WAY)
};

/// Config spelling ("bm", "sgbm").
const char* stereoMatcherName(StereoMatcher m) noexcept;

struct StereoReconstructionOptions {
  StereoMatcher matcher = StereoMatcher::kBlockMatching;
  int num_disparities = 32;  ///< search range, px, multiple of 16 (b f ≈ 20.6 px·m: 32 px ≈ 0.65 m)
  int block_size = 11;       ///< matching window, px, odd (BM: 5..255)
  int uniqueness_ratio = 15; ///< %, best match must beat the second best by this margin
  int texture_threshold = 10;  ///< BM only: minimum window texture
  int speckle_window = 100;  ///< px, speckle filter region size (0 = off)
  int speckle_range = 2;     ///< px, disparity variation inside a speckle region
  int disp12_max_diff = 1;   ///< px, left-right consistency check (< 0 = off)
  int pixel_step = 1;        ///< reproject every pixel_step-th row and column
  bool row_band = true;      ///< match only the rows that can see the slice (see file comment)
  double min_depth_m = 0.6;  ///< nearer points are not trusted (and bound the row band)
  double max_depth_m = 5.0;  ///< points farther along the optical axis only carve free space (to this range)
  double voxel_leaf_m = 0.3;       ///< pcl::VoxelGrid leaf (thesis §6.2)
  int voxel_min_points = 3;        ///< leaves with fewer points are dropped (isolated mismatches)
  /// Disparity uncertainty, px: a free-space ray stops short of the obstacle it saw by
  /// disparity_sigma_px · range² / (b f) (the depth uncertainty, eq. 2.4 differentiated), so
  /// an obstacle measured too far never erases the wall in front of it.
  double disparity_sigma_px = 0.2;
  /// Free-space rays are spaced this far apart at max_depth_m (m): ~one per map cell, so
  /// the fan of rays leaves no uncarved cells between them (see StereoCloud).
  double free_ray_spacing_m = 0.1;
  double slice_half_height_m = 0.2;  ///< keep |z − z_camera| ≤ this (thesis: 0.4 m slice)
  double ground_clearance_m = 0.15;  ///< ground removal: drop points below z = this
  double ceiling_z_m = 0.0;   ///< ceiling removal: drop points above this − ground_clearance_m (0 = off)

  /// Throws std::invalid_argument when out of range (MappingOptions::fromConfig names keys).
  void validate() const;
};

/// Float disparity image of the left camera, px; invalid pixels hold a negative value.
struct DisparityImage {
  int width = 0;
  int height = 0;
  int row_first = 0;  ///< rows outside [row_first, row_last) were not matched (invalid)
  int row_last = 0;
  std::vector<float> pixels;  ///< row-major, row 0 at the top
  [[nodiscard]] float at(int row, int col) const noexcept {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/// Counts of one frame's pipeline (how much each stage kept).
struct StereoStats {
  int matched_rows = 0;       ///< rows given to the matcher
  int valid_disparities = 0;  ///< reprojected pixels with a valid disparity
  int in_slice = 0;           ///< of those, points kept by ground removal and the slice
  int hits = 0;               ///< after the voxel grid: obstacle points
  int free_rays = 0;          ///< free-space rays
};

/// One frame's planar measurement in W (all points at z = camera height), LIDAR-like.
///
/// Obstacles and free space are measured apart: the obstacle points are the 0.3 m voxel
/// centroids of the thesis, but rays to them alone would be 0.3 m apart and leave most map
/// cells between them uncarved (0.1 m cells), so free space comes from a fan of rays, one per
/// group of image columns (free_ray_spacing_m apart at max depth), each to the nearest obstacle
/// point its columns saw in the slice — stopped short of it by its depth uncertainty — or to
/// max depth when they saw only farther points.
struct StereoCloud {
  core::TimeNs t_sample_ns = 0;
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< left camera centre
  std::vector<Eigen::Vector3d> hits_W;       ///< obstacle points (voxel centroids): occupied
  std::vector<Eigen::Vector3d> free_ends_W;  ///< ends of the free-space rays from origin_W
  StereoStats stats;
};

class StereoReconstruction {
 public:
  /// Throws std::invalid_argument for bad options.
  explicit StereoReconstruction(const StereoReconstructionOptions& options = {});
  ~StereoReconstruction();
  StereoReconstruction(const StereoReconstruction&) = delete;
  StereoReconstruction& operator=(const StereoReconstruction&) = delete;
  StereoReconstruction(StereoReconstruction&&) noexcept;
  StereoReconstruction& operator=(StereoReconstruction&&) noexcept;

  /// The whole pipeline for one frame with the camera pose R_CtoW, p_CinW (left camera,
  /// camera frame x right, y down, z forward; from the estimate: a frame carries no pose). Fills `out` (buffers reused). Returns false
  /// (and an empty cloud) when the frame is unusable (empty or mismatched images).
  bool process(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW, const Eigen::Vector3d& p_CinW,
               StereoCloud& out);

  /// Disparity only (for measurements against the renderer's truth). Same rows as process().
  bool computeDisparity(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW, DisparityImage& out);

  /// Every valid disparity of the matched rows reprojected into W, unfiltered (pixel_step
  /// applies): the raw cloud of the benchmark baseline. Returns false for an unusable frame.
  bool rawCloud(const core::StereoFrame& frame, const Eigen::Matrix3d& R_CtoW, const Eigen::Vector3d& p_CinW,
                std::vector<Eigen::Vector3f>& points_W);

  [[nodiscard]] const StereoReconstructionOptions& options() const noexcept { return options_; }
  /// One line for the start-of-run printout.
  [[nodiscard]] std::string describe() const;

 private:
  struct Impl;
  StereoReconstructionOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerobat::mapping
