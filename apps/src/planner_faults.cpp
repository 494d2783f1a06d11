#include "aerobat/apps/planner_faults.hpp"

namespace aerobat::apps {

PlannerFaults::PlannerFaults(const std::vector<core::FaultSpec>& faults) {
  for (const auto& f : faults) {
    if (f.kind == core::FaultKind::kPlannerInfeasible) windows_.push_back({f, f.cycles, false, false});
  }
}

bool PlannerFaults::discard(core::TimeNs t_ns, const Report& report) {
  bool discard = false;
  for (Window& w : windows_) {
    if (w.started && !w.ended && w.remaining == 0) {
      w.ended = true;
      report(w.spec, core::FaultPhase::kEnd, t_ns);
    }
    if (!w.started && t_ns >= w.spec.at_ns) {
      w.started = true;
      report(w.spec, core::FaultPhase::kStart, t_ns);
    }
    if (w.started && !w.ended && w.remaining > 0) {
      --w.remaining;
      discard = true;
    }
  }
  return discard;
}

void PlannerFaults::endAll(core::TimeNs t_ns, const Report& report) {
  for (Window& w : windows_) {
    if (!w.started || w.ended) continue;
    w.ended = true;
    report(w.spec, core::FaultPhase::kEnd, t_ns);
  }
}

}  // namespace aerobat::apps
