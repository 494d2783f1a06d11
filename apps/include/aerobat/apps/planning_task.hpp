#pragma once
/// \file planning_task.hpp
/// The `planning` task (thesis ch. 4): each period, one NmpcPlanner cycle from the latest
/// estimate on the latest map; a feasible result's TVLQR policy goes to control, an infeasible
/// one raises an infeasible_plan event while control keeps the previous policy (the failure
/// mode the thesis studies in ch. 6). Every cycle is logged for telemetry and the report.
///
/// The start state is predicted by the task's deadline (NmpcOptions::latency_s): that is when
/// the result becomes visible in lockstep and at the latest in real time, so both executors
/// hand the controller a plan that starts where the vehicle will be.

#include <memory>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/middleware/task.hpp"
#include "aerobat/planning/nmpc_planner.hpp"

namespace aerobat::apps {

class PlanningTask final : public middleware::Task {
 public:
  PlanningTask(const Mission& mission, Channels& channels);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;

 private:
  const Mission& mission_;
  Channels& ch_;
  planning::NmpcPlanner planner_;
  MapPtr map_;
  std::unique_ptr<planning::PlanResult> last_;        ///< previous cycle (warm start)
  PolicyPtr in_use_;                                   ///< newest policy handed to control
  std::shared_ptr<const PlanRecord> pending_record_;
  PolicyPtr pending_policy_;
  std::uint64_t cycle_ = 0;
};

}  // namespace aerobat::apps
