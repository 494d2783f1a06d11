#pragma once
/// \file control_task.hpp
/// The `control` task (thesis §4.4): u = K(t)(x − x0(t)) + u0(t) from the newest TVLQR policy
/// whose start time has come, clamped to the input limits. Policies that arrive before their
/// start time wait in a short queue in arrival order (start times increase): in real time the
/// planner publishes a plan milliseconds after its release, with a start time up to latency +
/// one knot interval later, so the next plan can arrive before the previous one has started;
/// a single "next" slot would let it displace the one whose start is due first (and, cycle after
/// cycle, let the active policy run out). Without a valid policy it holds
/// level flight and raises a no_policy event once per entry into that mode.
///
/// Level-flight hold: an infinite-horizon LQR about level trim at the start speed (A, B by
/// autodiff at the trim, Q and R of the mission's `control:` block, gain solved once at
/// construction). The reference is the straight, level line from where the vehicle was when the
/// hold began, along its heading then, at trim speed; position and yaw errors are taken in that
/// heading's frame, so the one gain (computed at yaw 0) serves every heading. If the LQR cannot
/// be solved for an airframe, the hold falls back to trim throttle with the surfaces servoed to
/// their trim deflections (said once in the setup report).

#include <array>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

class ControlTask final : public middleware::Task {
 public:
  ControlTask(const Mission& mission, Channels& channels);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;

  /// Fallback hold: surfaces servo to trim deflections, trim throttle (public for tests).
  [[nodiscard]] static core::InputVector holdCommand(const model::TrimResult& trim, const core::StateVector& x,
                                                     const control::InputLimits& limits);

  /// The LQR hold's command at `t_ns` for a hold that began at `t_hold_ns` in state `x_hold`
  /// (public for tests). Falls back to holdCommand() when the gain is not available.
  [[nodiscard]] core::InputVector levelHoldCommand(core::TimeNs t_ns, core::TimeNs t_hold_ns,
                                                   const core::StateVector& x_hold, const core::StateVector& x) const;
  /// Whether the LQR hold gain was solved (any thread after construction).
  [[nodiscard]] bool hasLqrHold() const noexcept { return hold_gain_ok_; }

 private:
  const Mission& mission_;
  Channels& ch_;
  /// Policies received but not started, oldest first (a fixed ring: no allocation per cycle).
  static constexpr std::size_t kMaxWaiting = 4;
  std::array<PolicyPtr, kMaxWaiting> waiting_{};
  std::size_t waiting_head_ = 0, waiting_count_ = 0;
  PolicyPtr active_;
  CommandMsg pending_;
  bool have_pending_ = false;
  bool was_holding_ = false;
  core::TimeNs t_hold_ns_ = 0;
  core::StateVector x_hold_ = core::StateVector::Zero();
  bool hold_gain_ok_ = false;
  Eigen::Matrix<double, core::kInputDim, core::kStateDim> hold_gain_ = decltype(hold_gain_)::Zero();
  Eigen::Vector3d trim_velocity_W_ = Eigen::Vector3d::Zero();  ///< position rate at trim, yaw 0
  std::uint64_t seq_ = 0, cycle_ = 0;
};

}  // namespace aerobat::apps
