#include "aerobat/apps/control_task.hpp"

#include "aerobat/control/lqr.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/linearization.hpp"

namespace aerobat::apps {

namespace {
/// Surface servo gain of the hold mode, 1/s: deflection errors close in ~0.1 s.
constexpr double kHoldServoGain = 10.0;
}  // namespace

ControlTask::ControlTask(const Mission& mission, Channels& channels)
    : middleware::Task(mission.task("control")), mission_(mission), ch_(channels) {
  // The hold's gain, once, before any thread starts (the CARE solve takes milliseconds).
  const model::FixedWingDynamics dynamics(mission.airframe);
  control::StateMatrix A;
  control::InputMatrix B;
  core::StateVector f;
  model::linearize(dynamics, mission.trim.x, mission.trim.u, A, B, &f);
  trim_velocity_W_ = f.segment<3>(core::sx::kPos);
  const control::SquareMatrix<core::kStateDim> Q = mission.nmpc.tvlqr.Q_diag.asDiagonal();
  const control::SquareMatrix<core::kInputDim> R = mission.nmpc.tvlqr.R_diag.asDiagonal();
  const auto lqr = control::solveLqr<core::kStateDim, core::kInputDim>(A, B, Q, R);
  hold_gain_ok_ = mission.trim.success && lqr.success && lqr.K.allFinite();
  if (hold_gain_ok_) hold_gain_ = lqr.K;
}

core::InputVector ControlTask::levelHoldCommand(core::TimeNs t_ns, core::TimeNs t_hold_ns,
                                                const core::StateVector& x_hold, const core::StateVector& x) const {
  if (!hold_gain_ok_) return holdCommand(mission_.trim, x, mission_.input_limits);
  const double yaw = x_hold[core::sx::kEuler + 2];
  const Eigen::Matrix3d R_heading = core::eulerToRotation(Eigen::Vector3d(0.0, 0.0, yaw));
  const double dt_s = core::nsToSeconds(t_ns - t_hold_ns);
  // Reference: trim, at the hold's start position moved along its heading, yaw = that heading.
  core::StateVector x_ref = mission_.trim.x;
  x_ref.segment<3>(core::sx::kPos) = x_hold.segment<3>(core::sx::kPos) + R_heading * trim_velocity_W_ * dt_s;
  x_ref[core::sx::kEuler + 2] = yaw;
  core::StateVector dx = x - x_ref;
  dx.segment<3>(core::sx::kPos) = R_heading.transpose() * dx.segment<3>(core::sx::kPos);
  for (int i = 0; i < 3; ++i) dx[core::sx::kEuler + i] = core::wrapAngle(dx[core::sx::kEuler + i]);
  const core::InputVector u = hold_gain_ * dx + mission_.trim.u;
  return u.cwiseMax(mission_.input_limits.u_min).cwiseMin(mission_.input_limits.u_max);
}

core::InputVector ControlTask::holdCommand(const model::TrimResult& trim, const core::StateVector& x,
                                           const control::InputLimits& limits) {
  core::InputVector u;
  u.head<3>() = kHoldServoGain * (trim.x.segment<3>(core::sx::kDefl) - x.segment<3>(core::sx::kDefl));
  u[3] = trim.u[3];
  return u.cwiseMax(limits.u_min).cwiseMin(limits.u_max);
}

void ControlTask::step(core::TimeNs t_release_ns) {
  ++cycle_;
  const auto est = ch_.estimate_to_control.read();
  if (est.generation == 0 || !est.value.valid) return;  // nothing to act on yet: sim holds trim
  PolicyPtr incoming;
  if (ch_.policy.tryRead(incoming) && incoming && incoming->valid()) {
    if (waiting_count_ == kMaxWaiting) {  // never seen: the oldest waiting one would start first
      waiting_[waiting_head_].reset();
      waiting_head_ = (waiting_head_ + 1) % kMaxWaiting;
      --waiting_count_;
    }
    waiting_[(waiting_head_ + waiting_count_) % kMaxWaiting] = std::move(incoming);
    ++waiting_count_;
  }
  // Switch to each waiting policy once its start time has come; the latest started one wins.
  while (waiting_count_ > 0 && waiting_[waiting_head_]->tStartNs() <= t_release_ns) {
    active_ = std::move(waiting_[waiting_head_]);
    waiting_head_ = (waiting_head_ + 1) % kMaxWaiting;
    --waiting_count_;
  }
  const bool usable = active_ && t_release_ns <= active_->tEndNs();
  if (usable) {
    pending_.u = active_->evaluate(t_release_ns, est.value.x, mission_.input_limits);
    pending_.policy_seq = active_->seq;
    pending_.holding = false;
  } else {
    if (!was_holding_) {
      t_hold_ns_ = t_release_ns;
      x_hold_ = est.value.x;
    }
    pending_.u = levelHoldCommand(t_release_ns, t_hold_ns_, x_hold_, est.value.x);
    pending_.policy_seq = 0;
    pending_.holding = true;
    if (!was_holding_ && active_) {
      emitEvent(ch_.control_events, core::EventKind::kNoPolicy, t_release_ns, "control",
                "policy expired without a successor: holding level flight", 0.0, cycle_);
    }
  }
  was_holding_ = pending_.holding;
  pending_.header = {est.value.header.t_sample_ns, 0, ++seq_};
  have_pending_ = true;
}

void ControlTask::commit(core::TimeNs t_visible_ns) {
  if (!have_pending_) return;
  pending_.header.t_publish_ns = t_visible_ns;
  ch_.command.write(pending_);
  (void)ch_.command_log.tryPush(pending_);
  have_pending_ = false;
}

}  // namespace aerobat::apps
