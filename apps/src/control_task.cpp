#include "aerobat/apps/control_task.hpp"

namespace aerobat::apps {

namespace {
/// Surface servo gain of the hold mode, 1/s: deflection errors close in ~0.1 s.
constexpr double kHoldServoGain = 10.0;
}  // namespace

ControlTask::ControlTask(const Mission& mission, Channels& channels)
    : middleware::Task(mission.task("control")), mission_(mission), ch_(channels) {
}

core::InputVector ControlTask::holdCommand(const sim::TrimResult& trim, const core::StateVector& x,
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
  if (ch_.policy.tryRead(incoming) && incoming && incoming->valid()) next_ = std::move(incoming);
  // Switch to the newest policy once its start time has come.
  if (next_ && next_->tStartNs() <= t_release_ns) active_ = std::move(next_);
  const bool usable = active_ && t_release_ns <= active_->tEndNs();
  if (usable) {
    pending_.u = active_->evaluate(t_release_ns, est.value.x, mission_.input_limits);
    pending_.policy_seq = active_->seq;
    pending_.holding = false;
  } else {
    pending_.u = holdCommand(mission_.trim, est.value.x, mission_.input_limits);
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
