#include "aerobat/apps/planning_task.hpp"

namespace aerobat::apps {

PlanningTask::PlanningTask(const Mission& mission, Channels& channels)
    : middleware::Task(mission.task("planning")),
      mission_(mission),
      ch_(channels),
      planner_(mission.airframe, mission.nmpc, mission.seed) {
}

void PlanningTask::step(core::TimeNs t_release_ns) {
  ++cycle_;
  MapPtr map;
  if (ch_.map_to_planning.tryRead(map) && map) map_ = std::move(map);
  const auto est = ch_.estimate_to_planning.read();
  if (!map_ || est.generation == 0 || !est.value.valid) return;

  planning::PlanRequest req;
  req.t_now_ns = t_release_ns;
  req.x_now = est.value.x;
  req.goal_W = mission_.goal.position_W;
  req.map = map_;
  req.previous = last_.get();
  req.command.policy = in_use_ ? in_use_.get() : nullptr;
  req.command.held_input = mission_.trim.u;
  req.command.limits = mission_.input_limits;
  req.command.control_period_s = 1.0 / mission_.task("control").rateHz();

  auto result = std::make_unique<planning::PlanResult>(planner_.plan(req));
  auto rec = std::make_shared<PlanRecord>();
  rec->header = {est.value.header.t_sample_ns, 0, result->seq};
  rec->feasible = result->feasible;
  rec->solve_ms = result->timings.transcription_ms;
  rec->cycle_ms = result->timings.total_ms;
  rec->max_defect = result->transcription.max_defect;
  rec->max_obstacle_violation_m = result->transcription.max_violation_m;
  rec->rrt_path = result->rrt_path;
  rec->smoothed_path = result->smoothed_samples;
  if (result->feasible) rec->trajectory = result->trajectory;
  pending_record_ = std::move(rec);
  if (result->feasible) {
    pending_policy_ = std::make_shared<const control::TvlqrPolicy>(result->policy);
  } else {
    emitEvent(ch_.planning_events, core::EventKind::kInfeasiblePlan, t_release_ns, "planning",
              result->failure.empty() ? "transcription infeasible" : result->failure,
              result->transcription.max_defect, cycle_);
  }
  last_ = std::move(result);
}

void PlanningTask::commit(core::TimeNs t_visible_ns) {
  if (pending_policy_) {
    in_use_ = pending_policy_;
    ch_.policy.write(std::move(pending_policy_));
    pending_policy_.reset();
  }
  if (pending_record_) {
    auto rec = std::const_pointer_cast<PlanRecord>(pending_record_);
    rec->header.t_publish_ns = t_visible_ns;
    (void)ch_.plan_log.tryPush(std::move(pending_record_));
    pending_record_.reset();
  }
}

}  // namespace aerobat::apps
