#pragma once
/// \file sim_true_world.hpp
/// The true world the perfect map prediction reads (mapping::TrueWorldView, thesis §6.4.2),
/// over the simulator: a noiseless copy of the mission's LIDAR and the world's exact ray
/// casts. The only way the true world reaches an algorithm module; the planning task builds
/// one for its MapPredictor when planner.prediction_s > 0.

#include "aerobat/mapping/true_world_view.hpp"
#include "aerobat/sim/lidar_model.hpp"
#include "aerobat/sim/sensor_options.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {

/// Thread safety: not thread-safe (the LIDAR model owns a generator); the predictor's owner
/// calls it. Holds the world by reference: it must outlive this view.
class SimTrueWorld final : public mapping::TrueWorldView {
 public:
  /// `lidar`: the mission's LIDAR; its range noise is switched off (a perfect prediction).
  SimTrueWorld(const sim::World& world, const sim::LidarOptions& lidar);

  void lidarScan(const Eigen::Vector3d& p_SinW, double yaw, core::LidarScan& out) override;
  [[nodiscard]] mapping::TrueRayHit raycast2D(const Eigen::Vector2d& origin_W, const Eigen::Vector2d& dir_W,
                                              double max_range_m) const override;

 private:
  const sim::World& world_;
  sim::LidarModel lidar_;
};

}  // namespace aerobat::apps
