#include "aerobat/mapping/mapping_options.hpp"

#include <sstream>

namespace aerobat::mapping {

MappingOptions MappingOptions::fromConfig(const core::ConfigNode& m) {
  MappingOptions o;
  OctomapMapperOptions& t = o.octomap;
  t.resolution_m = m.getNumber("resolution_m", t.resolution_m, 0.01, 1.0);
  t.hit_prob = m.getNumber("hit_prob", t.hit_prob, 0.51, 0.99);
  t.miss_prob = m.getNumber("miss_prob", t.miss_prob, 0.01, 0.49);
  t.clamp_min = m.getNumber("clamp_min", t.clamp_min, 0.001, 0.49);
  t.clamp_max = m.getNumber("clamp_max", t.clamp_max, 0.51, 0.999);
  t.flatten = m.get<bool>("flatten", t.flatten);
  t.plane_z_m = m.getNumber("plane_z_m", t.plane_z_m, 0.0, 100.0);
  t.slice_half_height_m = m.getNumber("slice_half_height_m", t.slice_half_height_m, 0.01, 5.0);

  StereoReconstructionOptions& s = o.stereo;
  s.slice_half_height_m = t.slice_half_height_m;
  s.voxel_leaf_m = m.getNumber("voxel_leaf_m", s.voxel_leaf_m, 0.01, 2.0);
  s.voxel_min_points = static_cast<int>(m.getInt("voxel_min_points", s.voxel_min_points, 1, 1000));
  s.disparity_sigma_px = m.getNumber("stereo_disparity_sigma_px", s.disparity_sigma_px, 0.0, 5.0);
  const std::string matcher = m.getEnum("stereo_matcher", stereoMatcherName(s.matcher), {"bm", "sgbm"});
  s.matcher = matcher == "bm" ? StereoMatcher::kBlockMatching : StereoMatcher::kSemiGlobal;
  s.num_disparities = static_cast<int>(m.getInt("num_disparities", s.num_disparities, 16, 256));
  if (s.num_disparities % 16 != 0) m.fail("num_disparities", "must be a multiple of 16 (allowed: 16, 32, ..., 256)");
  const long bs_min = s.matcher == StereoMatcher::kBlockMatching ? 5 : 1;
  s.block_size = static_cast<int>(m.getInt("block_size", s.block_size, bs_min, 51));
  if (s.block_size % 2 == 0) m.fail("block_size", "must be odd");
  s.uniqueness_ratio = static_cast<int>(m.getInt("uniqueness_ratio", s.uniqueness_ratio, 0, 100));
  s.pixel_step = static_cast<int>(m.getInt("stereo_pixel_step", s.pixel_step, 1, 16));
  s.min_depth_m = m.getNumber("stereo_min_depth_m", s.min_depth_m, 0.05, 100.0);
  s.max_depth_m = m.getNumber("stereo_max_depth_m", s.max_depth_m, 0.1, 100.0);
  if (s.max_depth_m <= s.min_depth_m) m.fail("stereo_max_depth_m", "must be greater than stereo_min_depth_m");
  s.ground_clearance_m = m.getNumber("ground_clearance_m", s.ground_clearance_m, 0.0, 10.0);
  s.ceiling_z_m = m.getNumber("ceiling_z_m", s.ceiling_z_m, 0.0, 100.0);

  o.frontier.min_cells = static_cast<int>(m.getInt("frontier_min_cells", o.frontier.min_cells, 1, 100000));
  o.frontier.start_search_radius_m =
      m.getNumber("frontier_start_radius_m", o.frontier.start_search_radius_m, 0.0, 10.0);
  o.prediction_stereo_rays = static_cast<int>(m.getInt("prediction_stereo_rays", o.prediction_stereo_rays, 2, 4096));
  return o;
}

MapPredictorOptions MappingOptions::predictorOptions(PredictionSensor sensor, double sensor_rate_hz,
                                                     const model::CameraGeometry& camera) const {
  MapPredictorOptions p;
  p.sensor = sensor;
  p.sensor_rate_hz = sensor_rate_hz;
  p.camera = camera;
  p.stereo_max_depth_m = stereo.max_depth_m;
  p.stereo_rays = prediction_stereo_rays;
  return p;
}

std::string MappingOptions::describe() const {
  std::ostringstream s;
  const OctomapMapperOptions& t = octomap;
  s << "mapping: octomap resolution " << t.resolution_m << " m, hit " << t.hit_prob << ", miss " << t.miss_prob
    << ", clamp [" << t.clamp_min << ", " << t.clamp_max << "], "
    << (t.flatten ? "flattened to z = " : "3D, slice default z = ") << t.plane_z_m << " m, slice +-" << t.slice_half_height_m << " m\n";
  const StereoReconstructionOptions& st = stereo;
  s << "mapping: stereo matcher " << stereoMatcherName(st.matcher) << ", num_disparities " << st.num_disparities
    << ", block_size " << st.block_size << ", uniqueness " << st.uniqueness_ratio << ", pixel_step "
    << st.pixel_step << ", depth [" << st.min_depth_m << ", " << st.max_depth_m << "] m, voxel_leaf "
    << st.voxel_leaf_m << " m (min " << st.voxel_min_points << " points), disparity sigma "
    << st.disparity_sigma_px << " px, ground_clearance " << st.ground_clearance_m << " m, ceiling_z " << st.ceiling_z_m
    << " m\n";
  s << "mapping: frontier min_cells " << frontier.min_cells << ", start_radius " << frontier.start_search_radius_m
    << " m; prediction stereo rays " << prediction_stereo_rays << "\n";
  return s.str();
}

}  // namespace aerobat::mapping
