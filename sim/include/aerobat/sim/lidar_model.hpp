#pragma once
/// \file lidar_model.hpp
/// Planar LIDAR (thesis §3.2.1, §6.5: pi/3 field of view, 100 beams, 10 m, 100 Hz) on a
/// roll/pitch gimbal: the scan plane is horizontal at the vehicle's height and centred on the
/// vehicle yaw. Ranges are exact ray casts against the true world (walls span floor to
/// ceiling, so a horizontal beam only meets walls), with optional Gaussian range noise.

#include <cstdint>

#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/sim/sensor_options.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::sim {

/// Simulated LIDAR. Holds the world by reference (it must outlive the model).
/// Thread safety: not thread-safe (owns its generator); call from the sim task.
class LidarModel {
 public:
  /// `seed` is the run seed; the model draws from core::Rng::stream(seed, "lidar").
  LidarModel(const World& world, const LidarOptions& options, std::uint64_t seed) noexcept;

  /// Scan from a sensor at p_SinW with heading `yaw` (rad). Beam k points at
  /// yaw + angle_min + k * angle_increment, angle_min = -fov / 2, the last beam at +fov / 2.
  /// A beam that hits nothing within range_m reads exactly range_m; noisy readings are
  /// clamped to [0, range_m].
  void scan(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_SinW, double yaw, core::LidarScan& out) noexcept;
  [[nodiscard]] core::LidarScan scan(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_SinW, double yaw) noexcept;

  /// Beam angle relative to the heading, rad.
  [[nodiscard]] double beamAngle(int k) const noexcept { return angle_min_ + k * angle_increment_; }
  [[nodiscard]] const LidarOptions& options() const noexcept { return options_; }

 private:
  const World& world_;
  LidarOptions options_;
  core::Rng rng_;
  double angle_min_;
  double angle_increment_;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::sim
