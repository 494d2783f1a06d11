#include "aerobat/estimation/estimator_options.hpp"

#include <sstream>

namespace aerobat::estimation {
namespace {

int getInt(const core::ConfigNode& cfg, const std::string& key, int fallback, int lo, int hi) {
  return static_cast<int>(cfg.getInt(key, fallback, lo, hi));
}

}  // namespace

EstimatorOptions EstimatorOptions::fromConfig(const core::ConfigNode& cfg) {
  EstimatorOptions o;
  o.window = getInt(cfg, "window", o.window, 2, 40);
  o.frame_stride = getInt(cfg, "frame_stride", o.frame_stride, 1, 10);
  o.max_frame_delay_s = cfg.getNumber("max_frame_delay_s", o.max_frame_delay_s, 0.0, 2.0);
  o.divergence_position_sigma_m =
      cfg.getNumber("divergence_position_sigma_m", o.divergence_position_sigma_m, 1e-3, 1e6);
  o.initial_attitude_sigma = cfg.getNumber("initial_attitude_sigma", o.initial_attitude_sigma, 1e-6, 1.0);
  o.initial_velocity_sigma = cfg.getNumber("initial_velocity_sigma", o.initial_velocity_sigma, 1e-6, 100.0);
  o.initial_position_sigma = cfg.getNumber("initial_position_sigma", o.initial_position_sigma, 1e-6, 100.0);

  ImuNoiseOptions& n = o.imu;
  n.accel_noise_sigma = cfg.getNumber("accel_noise_sigma", n.accel_noise_sigma, 1e-6, 100.0);
  n.gyro_noise_sigma = cfg.getNumber("gyro_noise_sigma", n.gyro_noise_sigma, 1e-8, 10.0);
  n.accel_bias_sigma = cfg.getNumber("accel_bias_sigma", n.accel_bias_sigma, 1e-8, 100.0);
  n.gyro_bias_sigma = cfg.getNumber("gyro_bias_sigma", n.gyro_bias_sigma, 1e-9, 10.0);
  n.accel_bias_walk = cfg.getNumber("accel_bias_walk", n.accel_bias_walk, 0.0, 10.0);
  n.gyro_bias_walk = cfg.getNumber("gyro_bias_walk", n.gyro_bias_walk, 0.0, 1.0);

  FrontEndOptions& f = o.front_end;
  f.max_features = getInt(cfg, "max_features", f.max_features, 4, 2000);
  f.grid_rows = getInt(cfg, "grid_rows", f.grid_rows, 1, 32);
  f.grid_cols = getInt(cfg, "grid_cols", f.grid_cols, 1, 32);
  f.fast_threshold = getInt(cfg, "fast_threshold", f.fast_threshold, 1, 255);
  f.min_feature_distance_px = cfg.getNumber("min_feature_distance_px", f.min_feature_distance_px, 1.0, 100.0);
  f.klt_window_px = getInt(cfg, "klt_window_px", f.klt_window_px, 5, 63);
  f.stereo_window_px = getInt(cfg, "stereo_window_px", f.stereo_window_px, 5, 63);
  f.klt_levels = getInt(cfg, "klt_levels", f.klt_levels, 0, 6);
  f.klt_max_iterations = getInt(cfg, "klt_max_iterations", f.klt_max_iterations, 1, 200);
  f.backward_check_px = cfg.getNumber("backward_check_px", f.backward_check_px, 0.0, 10.0);
  f.stereo_max_dv_px = cfg.getNumber("stereo_max_dv_px", f.stereo_max_dv_px, 0.1, 10.0);
  f.min_disparity_px = cfg.getNumber("min_disparity_px", f.min_disparity_px, 0.0, 100.0);
  f.max_disparity_px = cfg.getNumber("max_disparity_px", f.max_disparity_px, 1.0, 1000.0);
  f.use_ransac = cfg.get<bool>("use_ransac", f.use_ransac);
  f.ransac_threshold_px = cfg.getNumber("ransac_threshold_px", f.ransac_threshold_px, 0.05, 20.0);
  f.border_px = getInt(cfg, "border_px", f.border_px, 0, 50);

  UpdaterOptions& u = o.updater;
  u.feature_noise_px = cfg.getNumber("feature_noise_px", u.feature_noise_px, 1e-3, 50.0);
  u.chi2_confidence = cfg.getNumber("chi2_confidence", u.chi2_confidence, 0.5, 0.999999);
  u.ukf_alpha = cfg.getNumber("ukf_alpha", u.ukf_alpha, 1e-4, 3.0);
  u.ukf_kappa = cfg.getNumber("ukf_kappa", u.ukf_kappa, -5.0, 100.0);
  u.min_track_length = getInt(cfg, "min_track_length", u.min_track_length, 2, 40);
  u.max_update_features = getInt(cfg, "max_update_features", u.max_update_features, 1, 1000);
  u.min_depth_m = cfg.getNumber("min_depth_m", u.min_depth_m, 0.01, 10.0);
  u.max_depth_m = cfg.getNumber("max_depth_m", u.max_depth_m, 1.0, 10000.0);
  u.max_triangulation_rms_px = cfg.getNumber("max_triangulation_rms_px", u.max_triangulation_rms_px, 0.1, 100.0);

  try {
    o.validate();
  } catch (const core::ConfigError& e) {
    throw core::ConfigError(cfg.file() + ": " + e.what());
  }
  return o;
}

void EstimatorOptions::validate() const {
  auto fail = [](const std::string& what) { throw core::ConfigError("estimation options: " + what); };
  if (window < 2) fail("window must be at least 2");
  if (frame_stride < 1) fail("frame_stride must be at least 1");
  if (updater.min_track_length > window) {
    fail("min_track_length (" + std::to_string(updater.min_track_length) + ") must not exceed window (" +
         std::to_string(window) + ")");
  }
  if (front_end.klt_window_px % 2 == 0) fail("klt_window_px must be odd");
  if (front_end.stereo_window_px % 2 == 0) fail("stereo_window_px must be odd");
  if (front_end.max_features < front_end.grid_rows * front_end.grid_cols) {
    fail("max_features must be at least grid_rows * grid_cols (one per cell)");
  }
  if (front_end.min_disparity_px >= front_end.max_disparity_px) fail("min_disparity_px must be < max_disparity_px");
  if (updater.min_depth_m >= updater.max_depth_m) fail("min_depth_m must be < max_depth_m");
  // Sigma-point spread alpha^2 (n + kappa) must be positive for the 6-dof clone blocks.
  if (updater.ukf_alpha * updater.ukf_alpha * (6.0 + updater.ukf_kappa) <= 0.0) {
    fail("ukf_alpha^2 * (6 + ukf_kappa) must be positive");
  }
}

std::string EstimatorOptions::describe() const {
  std::ostringstream os;
  os << "estimation (S-UKF-LG): window " << window << " clones";
  if (frame_stride > 1) os << " (one per " << frame_stride << " frames)";
  os << ", max frame delay " << max_frame_delay_s
     << " s, divergence at position sigma " << divergence_position_sigma_m << " m\n"
     << "  initial sigma: attitude " << initial_attitude_sigma << " rad, velocity " << initial_velocity_sigma
     << " m/s, position " << initial_position_sigma << " m\n"
     << "  imu model: accel " << imu.accel_noise_sigma << " m/s^2 (bias " << imu.accel_bias_sigma << ", walk "
     << imu.accel_bias_walk << "), gyro " << imu.gyro_noise_sigma << " rad/s (bias " << imu.gyro_bias_sigma
     << ", walk " << imu.gyro_bias_walk << ") per sample\n"
     << "  front end: " << front_end.max_features << " features on a " << front_end.grid_rows << "x"
     << front_end.grid_cols << " grid, FAST " << front_end.fast_threshold << ", KLT " << front_end.klt_window_px
     << " px (stereo " << front_end.stereo_window_px << " px) x " << front_end.klt_levels << " levels, backward check " << front_end.backward_check_px
     << " px, stereo |dv| < " << front_end.stereo_max_dv_px << " px, disparity [" << front_end.min_disparity_px
     << ", " << front_end.max_disparity_px << "] px, RANSAC " << (front_end.use_ransac ? "on" : "off") << " ("
     << front_end.ransac_threshold_px << " px)\n"
     << "  update: feature noise " << updater.feature_noise_px << " px, chi2 " << updater.chi2_confidence
     << ", UKF alpha " << updater.ukf_alpha << " kappa " << updater.ukf_kappa << ", tracks >= "
     << updater.min_track_length << ", <= " << updater.max_update_features << " features per update, depth ["
     << updater.min_depth_m << ", " << updater.max_depth_m << "] m";
  return os.str();
}

}  // namespace aerobat::estimation
