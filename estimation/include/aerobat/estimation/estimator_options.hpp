#pragma once
/// \file estimator_options.hpp
/// Options of S-UKF-LG and its image front end, with defaults in the header (thesis §5.2.2 for
/// the noise figures), read from the mission's `estimation:` block by fromConfig() (flat keys,
/// each validated against its range; errors name file and key) and printed once at start with
/// describe().

#include <string>

#include "aerobat/core/config.hpp"

namespace aerobat::estimation {

/// The filter's IMU noise model (thesis eq. 5.3, 5.5). Measurement sigmas are per sample, like
/// sim::ImuOptions: the propagation turns them into a density with the actual sample interval.
struct ImuNoiseOptions {
  double accel_noise_sigma = 1.0;  ///< m/s^2 per sample (thesis: N(0, diag(1,1,1)))
  double gyro_noise_sigma = 0.1;   ///< rad/s per sample (thesis: N(0, diag(0.1,0.1,0.1)))
  double accel_bias_sigma = 0.1;   ///< m/s^2, initial standard deviation (thesis bias 0.1)
  double gyro_bias_sigma = 0.01;   ///< rad/s, initial standard deviation (thesis bias 0.01)
  double accel_bias_walk = 1e-4;   ///< m/s^2/sqrt(s), bias random walk
  double gyro_bias_walk = 1e-5;    ///< rad/s/sqrt(s), bias random walk
};

/// Image front end (stereo_front_end.hpp).
struct FrontEndOptions {
  int max_features = 150;  ///< tracked features kept, spread over the grid
  int grid_rows = 4;       ///< detection grid (cells get max_features / (rows * cols) each)
  int grid_cols = 5;
  int fast_threshold = 12;            ///< FAST corner intensity threshold, grey levels
  double min_feature_distance_px = 8.0;  ///< no new corner closer than this to a tracked one
  /// Temporal KLT window side, px (odd). Small: at 6 m/s the near walls loom by ~10 % per frame
  /// and the translation-only KLT drifts with the window size (scale error of the estimate).
  int klt_window_px = 9;
  /// Stereo KLT window side, px (odd). Small: the side walls, floor and ceiling are strongly
  /// slanted, so disparity varies across a window and a large one biases it (and the depth).
  int stereo_window_px = 9;
  int klt_levels = 3;                 ///< pyramid levels above the base image
  int klt_max_iterations = 30;
  double backward_check_px = 0.5;     ///< forward-backward KLT tolerance; 0 disables the check
  double stereo_max_dv_px = 1.5;      ///< rectified pair: |v_left - v_right| must be below this
  double min_disparity_px = 0.1;      ///< reject matches at or beyond infinity
  double max_disparity_px = 100.0;
  bool use_ransac = true;             ///< fundamental-matrix RANSAC between consecutive left frames
  double ransac_threshold_px = 1.0;
  int border_px = 4;                  ///< features closer than this to the image edge are dropped
};

/// MSCKF update (msckf_updater.hpp, thesis eq. 5.12-5.15).
struct UpdaterOptions {
  /// Pixel standard deviation of each coordinate, both cameras. 0.5 px matches the landmark
  /// camera (sim default) and is conservative for the KLT front end on rendered images, whose
  /// white residual is well below it (docs/benchmarks.md, costs quoted in code comments) but
  /// which also has slowly varying biases.
  double feature_noise_px = 0.5;
  double chi2_confidence = 0.95;   ///< gate on the projected residual of each feature
  /// Scaled unscented transform: sigma points at +-alpha sqrt(n + kappa) standard deviations.
  /// Small, as in the UKF-LG authors' UKF-M examples: with alpha ~ 1 the sigma points of a clone
  /// span its whole absolute position / yaw uncertainty (tens of cm, unobservable in VIO), the
  /// averaged slopes no longer cancel against the feature Jacobian in the null-space
  /// projection, and the filter gains spurious absolute information (position NEES > 10
  /// through the hallway turn in our tests). See msckf_updater.hpp.
  double ukf_alpha = 1e-3;
  double ukf_kappa = 0.0;
  int min_track_length = 3;        ///< observations (clones) a feature needs to be used
  int max_update_features = 60;    ///< cap per update (the longest tracks win), time budget
  double min_depth_m = 0.15;       ///< triangulated point must be in front of every camera
  double max_depth_m = 60.0;
  double max_triangulation_rms_px = 3.0;  ///< triangulation reprojection rms above this: dropped
};

/// Everything S-UKF-LG needs.
struct EstimatorOptions {
  int window = 12;                 ///< camera clones in the sliding window (W)
  /// Every frame_stride-th frame becomes a clone and an update; the front end still tracks every
  /// frame (1: every frame). A stride of k spans the window over k times as much flight.
  int frame_stride = 1;
  double max_frame_delay_s = 0.1;  ///< the filter lags the IMU by this much to accept late frames
  double divergence_position_sigma_m = 100.0;  ///< position sigma (any axis) above this = diverged
  double initial_attitude_sigma = 0.01;  ///< rad, when reset() gives no covariance
  double initial_velocity_sigma = 0.1;   ///< m/s
  double initial_position_sigma = 0.05;  ///< m
  ImuNoiseOptions imu;
  FrontEndOptions front_end;
  UpdaterOptions updater;

  /// Keys (all optional): window, frame_stride, max_frame_delay_s, divergence_position_sigma_m,
  /// initial_attitude_sigma, initial_velocity_sigma, initial_position_sigma,
  /// accel_noise_sigma, gyro_noise_sigma, accel_bias_sigma, gyro_bias_sigma, accel_bias_walk,
  /// gyro_bias_walk, max_features, grid_rows, grid_cols, fast_threshold,
  /// min_feature_distance_px, klt_window_px, stereo_window_px, klt_levels, klt_max_iterations, backward_check_px,
  /// stereo_max_dv_px, min_disparity_px, max_disparity_px, use_ransac, ransac_threshold_px,
  /// border_px, feature_noise_px, chi2_confidence, ukf_alpha, ukf_kappa, min_track_length,
  /// max_update_features, min_depth_m, max_depth_m, max_triangulation_rms_px.
  /// Throws core::ConfigError naming file, key and the allowed range.
  static EstimatorOptions fromConfig(const core::ConfigNode& cfg);
  /// Check cross-field constraints (fromConfig calls it; call it for options built in code).
  /// Throws core::ConfigError.
  void validate() const;
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::estimation
