#pragma once
/// \file mapping_options.hpp
/// Options of the observed-map pipeline, read from the mission's `mapping:` block: OctoMap
/// sensor model and slice (thesis §2.7, §6.2), stereo reconstruction (§2.6, §6.2), frontier
/// search (§6.3) and the stereo map prediction (§6.4.2). The prediction horizon
/// `prediction_s` is a `planner:` key (the planning task reads it).

#include <string>

#include "aerobat/core/config.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_predictor.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"
#include "aerobat/mapping/stereo_reconstruction.hpp"

namespace aerobat::mapping {

struct MappingOptions {
  OctomapMapperOptions octomap;
  StereoReconstructionOptions stereo;
  FrontierSearchOptions frontier;
  int prediction_stereo_rays = 64;  ///< rays per future camera pose in the stereo map prediction

  /// Read the `mapping:` node, validating each key with a ConfigError naming file, key and the
  /// allowed values. Keys (all optional):
  ///   resolution_m, hit_prob, miss_prob, clamp_min, clamp_max, flatten, plane_z_m,
  ///   slice_half_height_m (the slice band and the stereo cloud slice), voxel_leaf_m,
  ///   voxel_min_points, stereo_disparity_sigma_px,
  ///   stereo_matcher (bm | sgbm), num_disparities, block_size, uniqueness_ratio,
  ///   stereo_pixel_step, stereo_min_depth_m, stereo_max_depth_m, ground_clearance_m,
  ///   ceiling_z_m, frontier_min_cells, frontier_start_radius_m, prediction_stereo_rays.
  static MappingOptions fromConfig(const core::ConfigNode& mapping);

  /// Options of a MapPredictor for the mission's sensor: its rate (the LIDAR's or the
  /// camera's) and the camera geometry (for kStereo).
  [[nodiscard]] MapPredictorOptions predictorOptions(PredictionSensor sensor, double sensor_rate_hz,
                                                     const model::CameraGeometry& camera) const;

  /// One line per group of options, for the start-of-run printout.
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::mapping
