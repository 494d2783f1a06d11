#pragma once
/// \file control_task.hpp
/// The `control` task (thesis §4.4): u = K(t)(x − x0(t)) + u0(t) from the newest TVLQR policy
/// whose start time has come, clamped to the input limits. Without a valid policy it holds a
/// level-flight command (trim throttle, surfaces driven back to their trim deflections) and
/// raises a no_policy event once per entry into that mode.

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

  /// Level-flight hold: surfaces servo to trim deflections, trim throttle (public for tests).
  [[nodiscard]] static core::InputVector holdCommand(const sim::TrimResult& trim, const core::StateVector& x,
                                                     const control::InputLimits& limits);

 private:
  const Mission& mission_;
  Channels& ch_;
  PolicyPtr active_, next_;
  CommandMsg pending_;
  bool have_pending_ = false;
  bool was_holding_ = false;
  std::uint64_t seq_ = 0, cycle_ = 0;
};

}  // namespace aerobat::apps
