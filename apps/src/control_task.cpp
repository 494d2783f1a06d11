#include "aerobat/apps/control_task.hpp"

#include <cmath>

namespace aerobat::apps {

ControlTask::ControlTask(const middleware::TaskConfig& config, Options options, Ports ports)
    : middleware::Task(config), o_(std::move(options)), ports_(std::move(ports)) {}

void ControlTask::step(core::TimeNs t_release_ns) {
  ++cycle_;
  const auto est = ports_.estimate.read();
  if (est.generation == 0 || !est.value.valid) return;  // nothing to act on yet: sim holds trim
  PolicyPtr incoming;
  if (ports_.policy.tryRead(incoming)) policies_.offer(std::move(incoming));
  if (const control::TvlqrPolicy* active = policies_.activeAt(t_release_ns)) {
    pending_.u = active->evaluate(t_release_ns, est.value.x, o_.input_limits);
    pending_.policy_seq = active->seq;
    pending_.holding = false;
  } else {
    if (!was_holding_) {
      t_hold_ns_ = t_release_ns;
      x_hold_ = est.value.x;
      // Only a policy that ran out leaves a turn to make; before the first one, level.
      hold_turn_ = {};
      if (const control::TvlqrPolicy* last = policies_.lastActive()) {
        hold_turn_ = std::isfinite(last->exit_heading_rad)
                         ? o_.hold->turnTo(x_hold_, last->exit_heading_rad)
                             : o_.hold->entryTurn(x_hold_);
      }
    }
    pending_.u = o_.hold->command(t_release_ns, t_hold_ns_, x_hold_, est.value.x, hold_turn_);
    pending_.policy_seq = 0;
    pending_.holding = true;
    if (!was_holding_ && policies_.hadActive()) {
      emitEvent(ports_.events, core::EventKind::kNoPolicy, t_release_ns, "control",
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
  ports_.command.write(pending_);
  (void)ports_.log.tryPush(pending_);
  have_pending_ = false;
}

}  // namespace aerobat::apps
