#pragma once
/// \file landmark_camera.hpp
/// Landmark camera: the stereo rig's view of the world's landmarks (points on walls, from the
/// world YAML) as pixel measurements, instead of rendered images. For estimator tests and
/// the thesis §5.4 feature-visibility experiment. A landmark is seen when it is in front of
/// both cameras, projects inside both images and the ray from each camera centre reaches it
/// before any wall, floor or ceiling. Measurements get Gaussian pixel noise
/// (CameraOptions::landmark_noise_sigma, independent per coordinate and camera).

#include <array>
#include <cstdint>
#include <type_traits>

#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/model/camera_rig.hpp"
#include "aerobat/sim/sensor_options.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::sim {

/// One landmark seen by both cameras.
struct LandmarkObservation {
  std::int32_t id = -1;  ///< index into World::landmarks()
  Eigen::Vector2d uv_left = Eigen::Vector2d::Zero();   ///< px, noisy
  Eigen::Vector2d uv_right = Eigen::Vector2d::Zero();  ///< px, noisy
};

/// All landmarks seen at one instant; fixed capacity so it travels by value.
struct LandmarkFrame {
  static constexpr int kMaxLandmarks = 128;
  core::MsgHeader header;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< intrinsics, px
  double baseline_m = 0.0;
  int count = 0;    ///< valid entries in observations
  int dropped = 0;  ///< visible landmarks left out because the frame was full
  std::array<LandmarkObservation, kMaxLandmarks> observations{};
};
// Fixed-size: copying never allocates (Eigen members make it not formally trivially copyable).
static_assert(std::is_trivially_destructible_v<LandmarkFrame>);

/// Simulated landmark camera. Holds the world by reference (it must outlive the camera).
/// Thread safety: not thread-safe (owns its generator); call from the sim task.
class LandmarkCamera {
 public:
  /// Measured landmarks closer to a wall hit than this still count as visible: they sit on
  /// the wall surface the ray hits.
  static constexpr double kSurfaceTolerance = 0.02;  // m

  /// `seed` is the run seed; the camera draws from core::Rng::stream(seed, "landmarks").
  LandmarkCamera(const World& world, const CameraOptions& options, std::uint64_t seed) noexcept;

  /// Observe from a vehicle at p_BinW with heading `yaw` (rad); landmarks in id order.
  void observe(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_BinW, double yaw, LandmarkFrame& out) noexcept;

  /// Is landmark p_W visible from a camera centre (not occluded)?
  [[nodiscard]] bool lineOfSight(const Eigen::Vector3d& p_CinW, const Eigen::Vector3d& p_W) const noexcept;

  [[nodiscard]] const model::StereoRig& rig() const noexcept { return rig_; }

 private:
  const World& world_;
  CameraOptions options_;
  model::StereoRig rig_;
  core::Rng rng_;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::sim
