#pragma once
/// \file true_world_view.hpp
/// What perfect map prediction (thesis §6.4.2, map_predictor.hpp) reads of the *true* world:
/// noiseless scans of the vehicle's LIDAR and exact horizontal ray casts against the walls.
/// mapping never sees the simulator (DESIGN.md §1): the app implements this over sim::World
/// and sim::LidarModel (apps/sim_true_world.hpp) and hands it to the predictor. Nothing but
/// the predictor uses it; it stands for the thesis' perfect predictor, not for a sensor.

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"

namespace aerobat::mapping {

/// The first wall along a ray.
struct TrueRayHit {
  bool hit = false;
  double distance_m = 0.0;  ///< along the ray; the maximum range when nothing was hit
};

/// The true world, as far as map prediction needs it. Thread safety: that of the owner of
/// the predictor (one thread, the planning task's).
class TrueWorldView {
 public:
  virtual ~TrueWorldView() = default;

  /// A noiseless scan of the mission's LIDAR (its beams, field of view and range) from a
  /// sensor at p_SinW with heading `yaw` (rad): beam k at yaw + angle_min + k angle_increment,
  /// a beam that hits nothing reading exactly range_max.
  virtual void lidarScan(const Eigen::Vector3d& p_SinW, double yaw, core::LidarScan& out) = 0;

  /// The first wall along the horizontal ray from origin_W in the unit direction dir_W,
  /// within max_range_m.
  [[nodiscard]] virtual TrueRayHit raycast2D(const Eigen::Vector2d& origin_W, const Eigen::Vector2d& dir_W,
                                             double max_range_m) const = 0;
};

}  // namespace aerobat::mapping
