#pragma once
/// \file planner_faults.hpp
/// planner_infeasible:at=T:cycles=K (README, Faults): the K planning cycles from the first at or
/// after T that produce a plan have it treated as infeasible — not handed to control, logged
/// as infeasible with failure "injected fault: planner_infeasible" — so the stack's fallback
/// acts (control keeps the last policy until it runs out, then holds level flight). The fault
/// ends at the next cycle that plans. A plain class, time passed in (STYLE.md rule 1).
///
/// Threads: the planning task's thread only (endAll(): the thread that calls finish()).

#include <functional>
#include <vector>

#include "aerobat/core/fault_spec.hpp"

namespace aerobat::apps {

class PlannerFaults {
 public:
  using Report = std::function<void(const core::FaultSpec&, core::FaultPhase, core::TimeNs)>;

  /// Keeps the planner_infeasible faults of `faults`.
  explicit PlannerFaults(const std::vector<core::FaultSpec>& faults);

  [[nodiscard]] bool empty() const noexcept { return windows_.empty(); }
  /// A cycle released at `t_ns` produced a plan: true if the plan is to be discarded.
  [[nodiscard]] bool discard(core::TimeNs t_ns, const Report& report);
  /// At the end of the flight: end the faults still active.
  void endAll(core::TimeNs t_ns, const Report& report);

 private:
  struct Window {
    core::FaultSpec spec;
    long remaining = 0;  ///< cycles still to discard once started
    bool started = false, ended = false;
  };
  std::vector<Window> windows_;
};

}  // namespace aerobat::apps
