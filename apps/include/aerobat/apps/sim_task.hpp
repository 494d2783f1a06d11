#pragma once
/// \file sim_task.hpp
/// The `sim` task: integrates the flat-plate dynamics with the latest command (RK4 sub-steps
/// inside each period), samples the IMU, LIDAR and stereo camera at their rates, and ends the
/// flight on goal, collision or time limit. Its outputs are visible at its release (they
/// sample the world at that instant, DESIGN.md §4). It is the only task that holds the true
/// world; ground truth leaves it only as TruthSample (STYLE.md rule 12).

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/sim_faults.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/core/random.hpp"
#include "aerobat/middleware/task.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/sim/imu_model.hpp"
#include "aerobat/sim/landmark_camera.hpp"
#include "aerobat/sim/lidar_model.hpp"
#include "aerobat/sim/sensor_options.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {

using Outcome = core::Outcome;

class SimTask final : public middleware::Task {
 public:
  struct Options {
    std::shared_ptr<const sim::World> world;
    model::AirframeParams airframe;
    core::StateVector x0 = core::StateVector::Zero();  ///< initial state (perturbed trim)
    core::InputVector u_trim = core::InputVector::Zero();
    Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
    double goal_tolerance_m = 0.5;
    double time_limit_s = 60.0;
    int substeps = 4;  ///< RK4 sub-steps per step
    sim::ImuOptions imu;
    sim::LidarOptions lidar;
    sim::CameraOptions camera;
    unsigned long seed = 1;
    /// Injected faults (sim_faults.hpp); those that do not act in the sim are ignored.
    std::vector<core::FaultSpec> faults;
  };
  /// Unconnected sensor ports are not produced (no consumer in this mission).
  struct Ports {
    middleware::MailboxReader<CommandMsg> command;
    middleware::MailboxWriter<TruthSample> truth_to_estimation;  ///< truth pass-through, servo feedback
    middleware::QueueWriter<TruthSample, 4096> truth_log;
    middleware::QueueWriter<core::ImuSample, 512> imu;
    middleware::QueueWriter<core::LidarScan, 64> lidar;
    middleware::QueueWriter<FramePtr, 8> frames_to_estimation;
    middleware::QueueWriter<FramePtr, 8> frames_to_mapping;
    /// The landmark camera at the camera rate (the visibility cost's features without S-UKF-LG).
    middleware::QueueWriter<FeatureFramePtr, 8> landmarks;
    /// The newest frame sent, for aerobat/camera/left (dds.camera: true); connected only when
    /// frames are rendered for a consumer anyway, so it never makes the sim render.
    middleware::MailboxWriter<FramePtr> camera = {};
    EventWriter events;
  };

  /// `request_stop` ends the run (the executor's requestStop); called from this task's thread.
  SimTask(const middleware::TaskConfig& config, Options options, Ports ports, std::function<void()> request_stop);

  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  [[nodiscard]] bool outputsAtRelease() const noexcept override { return true; }
  /// Ends the faults still active (their `fault` end events).
  void finish() override;

  /// Any thread after run(); while running, a relaxed snapshot.
  [[nodiscard]] Outcome outcome() const noexcept { return outcome_.load(std::memory_order_acquire); }
  /// After run() only.
  [[nodiscard]] double flightTimeS() const noexcept { return core::nsToSeconds(t_last_ns_); }
  [[nodiscard]] double minClearanceM() const noexcept { return min_clearance_m_; }
  [[nodiscard]] const core::StateVector& state() const noexcept { return x_; }
  [[nodiscard]] Eigen::Vector3d collisionPoint() const noexcept { return collision_p_W_; }

 private:
  void finishFlight(Outcome o, core::TimeNs t_ns, std::string_view detail);
  /// The dynamics from the last release to `t_release_ns` under the newest command.
  void integrate(core::TimeNs t_release_ns);
  /// The camera's frame of this step, through the faults (black, or held back for later).
  void sampleCamera(core::TimeNs t_release_ns, const Eigen::Vector3d& p_W, double yaw);
  void reportFault(const core::FaultSpec& f, core::FaultPhase phase, core::TimeNs t_ns);

  Options o_;
  Ports ports_;
  std::function<void()> request_stop_;
  model::FixedWingDynamics dynamics_;
  sim::ImuModel imu_;
  sim::LidarModel lidar_;
  std::unique_ptr<sim::StereoCamera> camera_;  ///< only when a consumer needs frames
  std::unique_ptr<sim::LandmarkCamera> landmark_camera_;  ///< only when `landmarks` is connected
  sim::LandmarkFrame landmark_frame_;
  FeatureFramePtr landmarks_;
  core::TimeNs next_landmarks_ns_ = 0;
  SimFaults faults_;
  SimFaults::Report report_;

  core::StateVector x_;
  core::InputVector u_;          ///< command held since the last step (clamped)
  core::InputVector u_held_;     ///< the command applied in the last step (a stall's gap holds its throttle)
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
  std::vector<FramePtr> late_frames_;  ///< frame_delay: held frames due at this step, oldest first
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::apps
