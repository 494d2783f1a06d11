#pragma once
/// \file sim_task.hpp
/// The `sim` task: integrates the flat-plate dynamics with the latest command (RK4 sub-steps
/// inside each period), samples the IMU, LIDAR and stereo camera at their rates, and ends the
/// flight on goal, collision or time limit. Its outputs are visible at its release (they
/// sample the world at that instant, DESIGN.md §4).

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/core/random.hpp"
#include "aerobat/middleware/task.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/sim/imu_model.hpp"
#include "aerobat/sim/lidar_model.hpp"
#include "aerobat/sim/stereo_camera.hpp"

namespace aerobat::apps {

enum class Outcome : int { kRunning, kReached, kCollided, kTimeout, kAborted };
[[nodiscard]] const char* outcomeName(Outcome o) noexcept;

/// The initial state: trim at the start pose, perturbed uniformly (thesis §6.6.5).
[[nodiscard]] core::StateVector initialState(const Mission& mission);

class SimTask final : public middleware::Task {
 public:
  /// `request_stop` ends the run (the executor's requestStop); called from this task's thread.
  SimTask(const Mission& mission, Channels& channels, std::function<void()> request_stop);

  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  [[nodiscard]] bool outputsAtRelease() const noexcept override { return true; }

  /// Any thread after run(); while running, a relaxed snapshot.
  [[nodiscard]] Outcome outcome() const noexcept { return outcome_.load(std::memory_order_acquire); }
  /// After run() only.
  [[nodiscard]] double flightTimeS() const noexcept { return core::nsToSeconds(t_last_ns_); }
  [[nodiscard]] double minClearanceM() const noexcept { return min_clearance_m_; }
  [[nodiscard]] const core::StateVector& state() const noexcept { return x_; }
  [[nodiscard]] Eigen::Vector3d collisionPoint() const noexcept { return collision_p_W_; }

 private:
  void finishFlight(Outcome o, core::TimeNs t_ns, std::string_view detail);

  const Mission& mission_;
  Channels& ch_;
  std::function<void()> request_stop_;
  model::FixedWingDynamics dynamics_;
  sim::ImuModel imu_;
  sim::LidarModel lidar_;
  std::unique_ptr<sim::StereoCamera> camera_;  ///< only when a consumer needs frames
  bool want_lidar_ = false;
  bool want_frames_ = false;
  bool frames_to_mapping_ = false;     ///< stereo mapping reads frames
  bool frames_to_estimation_ = false;  ///< S-UKF-LG reads frames

  core::StateVector x_;
  core::InputVector u_;          ///< command held since the last step (clamped)
  core::TimeNs t_last_ns_ = -1;  ///< last release
  std::uint64_t cycle_ = 0;
  int imu_every_ = 1, lidar_every_ = 1;
  core::TimeNs next_frame_ns_ = 0;
  core::TimeNs frame_period_ns_ = 0;
  core::TimeNs time_limit_ns_ = 0;
  double min_clearance_m_ = 1e9;
  Eigen::Vector3d collision_p_W_ = Eigen::Vector3d::Zero();
  std::atomic<Outcome> outcome_{Outcome::kRunning};

  // Pending outputs of the last step (published in commit()).
  TruthSample truth_;
  core::ImuSample imu_sample_;
  bool have_imu_ = false;
  core::LidarScan scan_;
  bool have_scan_ = false;
  FramePtr frame_;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::apps
