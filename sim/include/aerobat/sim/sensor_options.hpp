#pragma once
/// \file sensor_options.hpp
/// Options of the simulated sensors, defaults from the thesis (§5.2.2 camera and IMU, §6.5
/// LIDAR). Each is read from its own YAML group (e.g. `ImuOptions::fromConfig(root.child("imu"))`),
/// validated on load, and printed once at start with describe(). The models themselves are
/// rate-free (time is passed in); `rate_hz` tells the sim task how often to sample them.

#include <numbers>
#include <string>

#include <Eigen/Core>

#include "aerobat/core/config.hpp"
#include "aerobat/model/camera_geometry.hpp"

namespace aerobat::sim {

/// IMU noise model (thesis §5.2.2): per-sample Gaussian noise plus a constant bias per axis.
struct ImuOptions {
  double rate_hz = 100.0;
  double accel_noise_sigma = 1.0;  ///< m/s^2, standard deviation of each sample (not a density)
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Constant(0.1);  ///< m/s^2
  double gyro_noise_sigma = 0.1;   ///< rad/s, per sample
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Constant(0.01);  ///< rad/s
  /// false: the biases are used as given (thesis: +0.1 and +0.01 on every axis);
  /// true: each axis' sign is drawn once per run (magnitude as given), from the seed.
  bool random_bias_sign = false;

  /// Keys: rate_hz, accel_noise_sigma, accel_bias, gyro_noise_sigma, gyro_bias (a number for
  /// all three axes or a list of three), bias_sign (fixed | random).
  static ImuOptions fromConfig(const core::ConfigNode& cfg);
  [[nodiscard]] std::string describe() const;
};

/// Planar LIDAR on a roll/pitch gimbal (thesis §3.2.1, §6.5).
struct LidarOptions {
  double rate_hz = 100.0;
  int beams = 100;
  double fov_rad = std::numbers::pi / 3.0;  ///< total horizontal field of view, centred on the heading
  double range_m = 10.0;
  double range_noise_sigma = 0.0;  ///< m, Gaussian, on beams that hit

  /// Keys: rate_hz, beams (2 to core::LidarScan::kMaxBeams), fov_rad, range_m, range_noise_sigma.
  static LidarOptions fromConfig(const core::ConfigNode& cfg);
  [[nodiscard]] std::string describe() const;
};

/// Rectified stereo pinhole pair on a roll/pitch gimbal (thesis §5.2.2: 30 Hz); its geometry
/// (320x240, hfov 1.5 rad, no distortion) is the model's, shared with the estimator and mapping.
struct CameraOptions {
  double rate_hz = 30.0;
  model::CameraGeometry geometry;     ///< width, height, hfov_rad, baseline_m
  double pixel_noise_sigma = 0.0;     ///< grey levels, Gaussian, added to rendered images
  double landmark_noise_sigma = 0.5;  ///< px, Gaussian, on landmark-camera measurements

  /// Keys: rate_hz, width, height, hfov_rad, baseline_m, pixel_noise_sigma, landmark_noise_sigma.
  static CameraOptions fromConfig(const core::ConfigNode& cfg);
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::sim
