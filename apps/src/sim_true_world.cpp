#include "aerobat/apps/sim_true_world.hpp"

namespace aerobat::apps {
namespace {

sim::LidarOptions noiseless(sim::LidarOptions o) {
  o.range_noise_sigma = 0.0;  // a perfect prediction
  return o;
}

}  // namespace

SimTrueWorld::SimTrueWorld(const sim::World& world, const sim::LidarOptions& lidar)
    : world_(world), lidar_(world, noiseless(lidar), 0) {}

void SimTrueWorld::lidarScan(const Eigen::Vector3d& p_SinW, double yaw, core::LidarScan& out) {
  lidar_.scan(0, p_SinW, yaw, out);
}

mapping::TrueRayHit SimTrueWorld::raycast2D(const Eigen::Vector2d& origin_W, const Eigen::Vector2d& dir_W,
                                            double max_range_m) const {
  const sim::RayHit2D h = world_.raycast2D(origin_W, dir_W, max_range_m);
  return {h.hit, h.distance};
}

}  // namespace aerobat::apps
