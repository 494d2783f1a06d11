#include "aerobat/sim/imu_model.hpp"

namespace aerobat::sim {

ImuModel::ImuModel(const ImuOptions& options, std::uint64_t seed) noexcept
    : options_(options),
      rng_(core::Rng::stream(seed, "imu")),
      accel_bias_(options.accel_bias),
      gyro_bias_(options.gyro_bias) {
  if (options_.random_bias_sign) {
    for (int i = 0; i < 3; ++i) {
      if (rng_.uniform() < 0.5) accel_bias_[i] = -accel_bias_[i];
    }
    for (int i = 0; i < 3; ++i) {
      if (rng_.uniform() < 0.5) gyro_bias_[i] = -gyro_bias_[i];
    }
  }
}

core::ImuSample ImuModel::measure(core::TimeNs t_sample_ns, const Eigen::Vector3d& specific_force_B,
                                  const Eigen::Vector3d& omega_B) noexcept {
  core::ImuSample s;
  s.header.t_sample_ns = t_sample_ns;
  s.header.seq = seq_++;
  for (int i = 0; i < 3; ++i) {
    s.accel_B[i] = specific_force_B[i] + accel_bias_[i] + options_.accel_noise_sigma * rng_.normal();
  }
  for (int i = 0; i < 3; ++i) {
    s.gyro_B[i] = omega_B[i] + gyro_bias_[i] + options_.gyro_noise_sigma * rng_.normal();
  }
  return s;
}

}  // namespace aerobat::sim
