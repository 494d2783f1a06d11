#include "aerobat/apps/planning_task.hpp"

#include <limits>
#include <optional>

#include "aerobat/apps/problem_log.hpp"
#include "aerobat/mapping/prediction_poses.hpp"
#include "aerobat/planning/known_space.hpp"

namespace aerobat::apps {

PlanningTask::PlanningTask(const middleware::TaskConfig& config, Options options, Ports ports)
    : middleware::Task(config),
      o_(std::move(options)),
      ports_(std::move(ports)),
      planner_(o_.airframe, o_.nmpc, o_.seed),
      faults_(o_.faults),
      report_([this](const core::FaultSpec& f, core::FaultPhase phase, core::TimeNs t) {
        emitFaultEvent(ports_.events, f, phase, t, "planning", cycle_);
      }),
      frontier_search_(o_.nmpc.frontier.search) {
  frontier_horizon_ = o_.nmpc.geometry.horizon.method != planning::HorizonMethod::kTime;
}

MapPtr PlanningTask::predictedMap(const EstimateMsg& estimate, core::TimeNs t_now_ns) {
  if (!o_.predictor || map_->grid().empty()) return map_;
  const std::vector<mapping::SensorPose> poses =
      mapping::predictionPoses(tracked_, {estimate.x, estimate.header.t_sample_ns}, t_now_ns, o_.prediction_s,
                               o_.predictor->sensorRateHz());
  (void)o_.predictor->predict(map_->grid(), poses, predicted_grid_);
  return mapping::MapSnapshot::build(predicted_grid_, map_->unknownPolicy(), map_->tSampleNs(),
                                     ++predicted_seq_);
}

MapPtr PlanningTask::withGoalFree(MapPtr map) const {
  const double r = o_.nmpc.goal_free_radius_m;
  const Eigen::Vector2d goal = o_.goal_W.head<2>();
  if (!(r > 0.0) || !o_.observed_map || !planning::anyUnknownWithin(map->grid(), goal, r)) return map;
  // The field is built on first use, in this task: most cycles of the frontier methods plan on
  // the known-space field instead.
  return mapping::MapSnapshot::build(planning::withVehicleFootprint(map->grid(), goal, r), map->unknownPolicy(),
                                     map->tSampleNs(), map->seq(), mapping::FieldBuild::kOnFirstUse);
}

std::shared_ptr<PlanRecord> PlanningTask::record(const planning::PlanResult& result, const EstimateMsg& est,
                                                 double map_age_s) const {
  auto rec = std::make_shared<PlanRecord>();
  rec->header = {est.header.t_sample_ns, 0, result.seq};
  rec->feasible = result.feasible;
  rec->solve_ms = result.timings.transcription_ms;
  rec->cycle_ms = result.timings.total_ms;
  rec->max_defect = result.transcription.max_defect;
  rec->max_obstacle_violation_m = result.transcription.max_violation_m;
  rec->rrt_ms = result.timings.rrt_ms;
  rec->rrt_reused = result.rrt_reused;
  rec->start_W = result.start_state.head<3>();
  rec->horizon_W = result.horizon.p_W;
  rec->horizon_speed_mps = result.horizon.v_W.norm();
  rec->horizon_rule = planning::horizonRuleName(result.horizon.rule);
  rec->iterations = result.transcription.iterations;
  if (result.transcription.al_rounds > 0) rec->seed = result.transcription.warm_started ? "warm" : "cold";
  rec->failure = result.failure;
  rec->recovery = result.recovery;
  rec->map_age_s = map_age_s;
  rec->exit_heading_rad = result.feasible ? result.policy.exit_heading_rad : std::numeric_limits<double>::quiet_NaN();
  rec->features = result.transcription.features;
  rec->visibility_first_feasible = result.transcription.visibility_first_feasible;
  rec->visibility = result.transcription.visibility;
  rec->visibility_iterations = result.transcription.visibility_iterations;
  rec->rrt_path = result.rrt_path;
  rec->smoothed_path = result.smoothed_samples;
  if (result.feasible) rec->trajectory = result.trajectory;
  return rec;
}

std::shared_ptr<RecordedProblem> PlanningTask::recordedProblem(const planning::PlanResult& result,
                                                               const MapPtr& planning_map, bool known_space,
                                                               const EstimateMsg& est, core::TimeNs t_plan_ns) const {
  auto rp = std::make_shared<RecordedProblem>();
  rp->seq = result.seq;
  rp->t_plan_ns = t_plan_ns;
  rp->problem = result.problem;
  if (known_space) {
    rp->grid = {map_, &map_->grid()};  // aliases the snapshot
    rp->unknown = mapping::UnknownPolicy::kOccupied;
    rp->known_space = true;
    rp->footprint_p_W = est.x.segment<2>(core::sx::kPos);
    rp->footprint_m = o_.nmpc.known_space_footprint_m;
    // The snapshot's field is read only when a dilation is configured: in lockstep it is built
    // on first use, and the default flights never need it.
    rp->dilation_m = o_.nmpc.known_space_dilation_m > 0.0
                         ? o_.nmpc.knownSpaceDilation(map_->distanceField().distance(rp->footprint_p_W))
                         : 0.0;
  } else {
    rp->grid = {planning_map, &planning_map->grid()};
    rp->unknown = planning_map->unknownPolicy();
  }
  if (result.transcription.warm_started && last_) rp->warm_start = last_->trajectory;
  rp->feasible = result.trajectory.feasible;
  rp->iterations = result.transcription.iterations;
  rp->visibility = result.transcription.visibility;
  return rp;
}

void PlanningTask::step(core::TimeNs t_release_ns) {
  std::optional<core::TimeNs> t_budget0_ns;  // the cycle budget counts from here
  if (o_.budget_clock != nullptr) t_budget0_ns = o_.budget_clock->nowNs();
  ++cycle_;
  t_last_release_ns_ = t_release_ns;
  MapPtr map;
  if (ports_.map.tryRead(map) && map) map_ = withGoalFree(std::move(map));
  const auto est = ports_.estimate.read();
  if (!map_ || est.generation == 0 || !est.value.valid) return;

  planning::PlanRequest req;
  req.t_now_ns = t_release_ns;
  req.x_now = est.value.x;
  req.goal_W = o_.goal_W;
  const MapPtr planning_map = predictedMap(est.value, t_release_ns);
  req.map = planning_map;
  if (planning_map != map_) req.current_grid = &map_->grid();
  if (frontier_horizon_) {
    auto frontiers = std::make_shared<mapping::FrontierSet>();
    frontier_search_.find(map_->grid(), est.value.x.segment<2>(core::sx::kPos), *frontiers);
    req.frontiers = std::move(frontiers);
  }
  // The current map's known free space (not the prediction's: thesis §6.4.3 plans only
  // within the known map), around the vehicle's position.
  std::optional<mapping::DistanceField2D> known_field;
  if (o_.nmpc.known_space && !map_->grid().empty()) {
    const Eigen::Vector2d p_W = est.value.x.segment<2>(core::sx::kPos);
    const double dilation_m = o_.nmpc.known_space_dilation_m > 0.0
                                  ? o_.nmpc.knownSpaceDilation(map_->distanceField().distance(p_W))
                                  : 0.0;
    known_field.emplace(planning::knownSpaceField(map_->grid(), p_W, o_.nmpc.known_space_footprint_m, dilation_m));
    req.known_field = &*known_field;
  }
  if (ports_.features.connected()) {
    const auto f = ports_.features.read();
    if (f.generation > 0 && f.value) req.features = {f.value, &f.value->p_W};  // aliases the message
  }
  req.budget_clock = o_.budget_clock;
  req.budget_start_ns = t_budget0_ns;
  req.timing_clock = &timing_clock_;
  req.previous = last_.get();
  if (o_.observed_map) req.map_age_s = core::nsToSeconds(t_release_ns - map_->tSampleNs());
  if (!tracked_.empty()) req.last_feasible = &tracked_;
  req.command.policy = in_use_ ? in_use_.get() : nullptr;
  req.command.held_input = o_.u_trim;
  req.command.limits = o_.input_limits;
  req.command.control_period_s = o_.control_period_s;

  auto result = std::make_unique<planning::PlanResult>(planner_.plan(req));
  if (!faults_.empty() && faults_.discard(t_release_ns, report_)) {
    // As if the planner had rejected it: no policy, no warm start from it next cycle.
    result->feasible = false;
    result->failure = "injected fault: planner_infeasible";
  }
  pending_record_ = record(*result, est.value, req.map_age_s);
  if (o_.record_problems && result->transcription.al_rounds > 0) {
    pending_record_->problem = recordedProblem(*result, planning_map, known_field.has_value(), est.value, t_release_ns);
  }
  if (result->feasible) {
    tracked_ = result->trajectory;
    pending_policy_ = std::make_shared<const control::TvlqrPolicy>(result->policy);
  } else {
    emitEvent(ports_.events, core::EventKind::kInfeasiblePlan, t_release_ns, "planning",
              result->failure.empty() ? "transcription infeasible" : result->failure,
              result->transcription.max_defect, cycle_);
  }
  last_ = std::move(result);
}

void PlanningTask::finish() {
  if (!faults_.empty()) faults_.endAll(t_last_release_ns_, report_);
}

void PlanningTask::commit(core::TimeNs t_visible_ns) {
  if (pending_policy_) {
    in_use_ = pending_policy_;
    ports_.policy.write(std::move(pending_policy_));
    pending_policy_.reset();
  }
  if (pending_record_) {
    pending_record_->header.t_publish_ns = t_visible_ns;
    (void)ports_.log.tryPush(PlanPtr(std::move(pending_record_)));
    pending_record_.reset();
  }
}

}  // namespace aerobat::apps
