#pragma once
/// \file control_task.hpp
/// The `control` task (thesis §4.4): u = K(t)(x − x0(t)) + u0(t) from the newest TVLQR policy
/// whose start time has come (control::PolicySwitcher), clamped to the input limits. Without a
/// valid policy it flies control::LevelFlightHold and raises a no_policy event once per entry
/// into that mode after a policy ran out. A hold after a policy ran out turns to that policy's
/// exit heading when it carries one (planner.exit_clear_m > 0), else keeps its yaw rate for
/// control.hold_turn_s (LevelFlightHold); a hold before the first policy flies level.

#include <memory>

#include "aerobat/apps/channels.hpp"
#include "aerobat/control/level_flight_hold.hpp"
#include "aerobat/control/policy_switcher.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

class ControlTask final : public middleware::Task {
 public:
  struct Options {
    control::InputLimits input_limits;
    std::shared_ptr<const control::LevelFlightHold> hold;  ///< built before the run (a CARE solve)
  };
  struct Ports {
    middleware::MailboxReader<EstimateMsg> estimate;
    middleware::MailboxReader<PolicyPtr> policy;
    middleware::MailboxWriter<CommandMsg> command;
    middleware::QueueWriter<CommandMsg, 4096> log;
    EventWriter events;
  };
  ControlTask(const middleware::TaskConfig& config, Options options, Ports ports);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;

 private:
  Options o_;
  Ports ports_;
  control::PolicySwitcher policies_;
  CommandMsg pending_;
  bool have_pending_ = false;
  bool was_holding_ = false;
  core::TimeNs t_hold_ns_ = 0;
  core::StateVector x_hold_ = core::StateVector::Zero();
  control::HoldTurn hold_turn_;  ///< the hold's turn (entry yaw rate or toward the exit heading)
  std::uint64_t seq_ = 0, cycle_ = 0;
};

}  // namespace aerobat::apps
