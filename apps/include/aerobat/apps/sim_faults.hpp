#pragma once
/// \file sim_faults.hpp
/// The faults that act in the sim task (README, Faults): on its sensor outputs
/// (camera_blackout, imu_spike, imu_bias_step, lidar_dropout), on the frames' delivery
/// (frame_delay), and the `fault` events of a sim_stall (the stall itself is the executor's,
/// Executor::injectStall). A plain class, time passed in (STYLE.md rule 1).
///
/// A fault acts on the sim steps from the first release at or after its `at` until the first
/// release at or after its end (`at + for`; imu_spike: the release after the one IMU sample it
/// corrupted; sim_stall: the release after the stalled one; imu_bias_step: the end of the
/// flight). Each start and end is reported once, at that release.
///
/// Threads: the sim task's thread only.

#include <deque>
#include <functional>
#include <vector>

#include "aerobat/apps/channels.hpp"
#include "aerobat/core/fault_spec.hpp"

namespace aerobat::apps {

class SimFaults {
 public:
  /// Called for each start and end: the fault, which, and the release it happened at.
  using Report = std::function<void(const core::FaultSpec&, core::FaultPhase, core::TimeNs)>;

  /// Keeps the faults of `faults` that act in the sim; the others are ignored.
  explicit SimFaults(const std::vector<core::FaultSpec>& faults);

  [[nodiscard]] bool empty() const noexcept { return windows_.empty(); }

  /// At each release, before sampling: start and end the faults due at `t_ns`.
  void advance(core::TimeNs t_ns, const Report& report);
  /// At the end of the flight: end every fault still active (imu_bias_step always is).
  void endAll(core::TimeNs t_ns, const Report& report);

  /// camera_blackout active: the frames of this step are black.
  [[nodiscard]] bool cameraBlack() const noexcept { return active(core::FaultKind::kCameraBlackout); }
  /// lidar_dropout active: no scan this step.
  [[nodiscard]] bool lidarDropped() const noexcept { return active(core::FaultKind::kLidarDropout); }
  /// Add the active imu_bias_step biases and a pending imu_spike (once) to `sample`.
  void corruptImu(core::ImuSample& sample);
  /// The delay of frames sampled at this step (frame_delay active), else 0.
  [[nodiscard]] core::TimeNs frameDelayNs() const noexcept;

  /// frame_delay: hold `frame` until run time `t_due_ns`.
  void holdFrame(FramePtr frame, core::TimeNs t_due_ns);
  /// The held frames due at `t_ns`, oldest first (cleared at each call).
  const std::vector<FramePtr>& dueFrames(core::TimeNs t_ns);

  /// A copy of `frame` with both images black (zero intensity).
  [[nodiscard]] static FramePtr blackFrame(const core::StereoFrame& frame);

 private:
  struct Window {
    core::FaultSpec spec;
    core::TimeNs end_ns = 0;           ///< ends at the first release at or after it (and after the start)
    core::TimeNs t_started_ns = -1;    ///< release it started at; -1: not yet
    bool ended = false;
    bool spike_used = false;           ///< imu_spike: its sample was corrupted
    [[nodiscard]] bool active() const noexcept { return t_started_ns >= 0 && !ended; }
  };
  struct Held {
    FramePtr frame;
    core::TimeNs t_due_ns = 0;
  };

  [[nodiscard]] bool active(core::FaultKind k) const noexcept;

  std::vector<Window> windows_;
  std::deque<Held> held_;
  std::vector<FramePtr> due_;
};

}  // namespace aerobat::apps
