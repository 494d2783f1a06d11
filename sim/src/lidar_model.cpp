#include "aerobat/sim/lidar_model.hpp"

#include <algorithm>
#include <cmath>

namespace aerobat::sim {

LidarModel::LidarModel(const World& world, const LidarOptions& options, std::uint64_t seed) noexcept
    : world_(world),
      options_(options),
      rng_(core::Rng::stream(seed, "lidar")),
      angle_min_(-0.5 * options.fov_rad),
      angle_increment_(0.0) {
  options_.beams = std::clamp(options_.beams, 1, core::LidarScan::kMaxBeams);  // fromConfig validates
  if (options_.beams > 1) angle_increment_ = options_.fov_rad / (options_.beams - 1);
}

void LidarModel::scan(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_SinW, double yaw,
                      core::LidarScan& out) noexcept {
  out.header.t_sample_ns = t_sample_ns;
  out.header.seq = seq_++;
  out.angle_min = angle_min_;
  out.angle_increment = angle_increment_;
  out.range_max = options_.range_m;
  out.beam_count = options_.beams;
  const Eigen::Vector2d origin = p_SinW.head<2>();
  for (int k = 0; k < options_.beams; ++k) {
    const RayHit2D hit = world_.raycast2D(origin, yaw + beamAngle(k), options_.range_m);
    double r = hit.hit ? hit.distance : options_.range_m;
    if (hit.hit && options_.range_noise_sigma > 0.0) {
      r = std::clamp(r + options_.range_noise_sigma * rng_.normal(), 0.0, options_.range_m);
    }
    out.ranges[static_cast<std::size_t>(k)] = static_cast<float>(r);
  }
  std::fill(out.ranges.begin() + options_.beams, out.ranges.end(), 0.0F);
}

core::LidarScan LidarModel::scan(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_SinW, double yaw) noexcept {
  core::LidarScan s;
  scan(t_sample_ns, p_SinW, yaw, s);
  return s;
}

}  // namespace aerobat::sim
