#pragma once
/// \file imu_model.hpp
/// IMU measurement model (thesis §3.2.3, §5.2.2): true specific force and angular rate in the
/// body frame, plus a constant bias and white Gaussian noise on every axis:
///   accel = f_B + b_a + n_a,  n_a ~ N(0, accel_noise_sigma^2 I)
///   gyro  = omega_B + b_g + n_g,  n_g ~ N(0, gyro_noise_sigma^2 I)
/// The sigmas are per sample (the thesis' N(0, diag(1,1,1)) and N(0, diag(0.1,0.1,0.1))), so
/// they do not scale with the rate. The biases are fixed for the run: as configured, or with
/// a random sign per axis drawn once at construction (ImuOptions::random_bias_sign).

#include <cstdint>

#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/sim/sensor_options.hpp"

namespace aerobat::sim {

/// Simulated IMU. Thread safety: not thread-safe (owns its generator); call from the sim task.
class ImuModel {
 public:
  /// `seed` is the run seed; the model draws from core::Rng::stream(seed, "imu").
  ImuModel(const ImuOptions& options, std::uint64_t seed) noexcept;

  /// One sample. `specific_force_B` = R_BtoW^T (a_W - g_W) in m/s^2 and `omega_B` in rad/s,
  /// both true values from the dynamics. Stamps t_sample_ns and the next sequence number.
  [[nodiscard]] core::ImuSample measure(core::TimeNs t_sample_ns, const Eigen::Vector3d& specific_force_B,
                                        const Eigen::Vector3d& omega_B) noexcept;

  [[nodiscard]] const Eigen::Vector3d& accelBias() const noexcept { return accel_bias_; }  ///< m/s^2
  [[nodiscard]] const Eigen::Vector3d& gyroBias() const noexcept { return gyro_bias_; }    ///< rad/s
  [[nodiscard]] const ImuOptions& options() const noexcept { return options_; }

 private:
  ImuOptions options_;
  core::Rng rng_;
  Eigen::Vector3d accel_bias_;
  Eigen::Vector3d gyro_bias_;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::sim
