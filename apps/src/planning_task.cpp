#include "aerobat/apps/planning_task.hpp"

#include <optional>

#include "aerobat/apps/mapping_task.hpp"
#include "aerobat/model/camera_rig.hpp"
#include "aerobat/planning/known_space.hpp"

namespace aerobat::apps {

PlanningTask::PlanningTask(const Mission& mission, Channels& channels, const core::WallClock* budget_clock)
    : middleware::Task(mission.task("planning")),
      mission_(mission),
      ch_(channels),
      planner_(mission.airframe, mission.nmpc, mission.seed),
      budget_clock_(budget_clock),
      frontier_search_(mission.nmpc.frontier.search) {
  frontier_horizon_ = mission.nmpc.geometry.horizon.method != planning::HorizonMethod::kTime;
  if (mission.prediction_s > 0.0) {
    const auto sensor = mission.sensor == "stereo" ? mapping::PredictionSensor::kStereo : mapping::PredictionSensor::kLidar;
    const double rate_hz = sensor == mapping::PredictionSensor::kStereo ? mission.camera.rate_hz : mission.lidar.rate_hz;
    true_world_ = std::make_unique<SimTrueWorld>(*mission.world, mission.lidar);
    predictor_ = std::make_unique<mapping::MapPredictor>(
        *true_world_, mission.mapping.predictorOptions(sensor, rate_hz, mission.camera.geometry));
  }
}

MapPtr PlanningTask::predictedMap(const EstimateMsg& estimate, core::TimeNs t_now_ns) {
  if (!predictor_ || map_->grid().empty()) return map_;
  const bool stereo = predictor_->options().sensor == mapping::PredictionSensor::kStereo;
  const auto pose_at = [&](double t_s) {
    const core::TimeNs t_ns = t_now_ns + core::secondsToNs(t_s);
    EstimatedSensorPose p;
    if (!tracked_.empty() && t_ns <= tracked_.tEndNs()) {
      const core::StateVector x = tracked_.stateAt(t_ns);
      p.p_BinW = x.segment<3>(core::sx::kPos);
      p.yaw = x[core::sx::kEuler + 2];
    } else {
      p = extrapolatePose(estimate, t_ns);
    }
    mapping::SensorPose s;
    s.p_W = stereo ? model::StereoRig::leftPose(p.p_BinW, p.yaw).p_CinW : p.p_BinW;
    s.yaw = p.yaw;
    return s;
  };
  const std::vector<mapping::SensorPose> poses =
      mapping::MapPredictor::samplePoses(pose_at, mission_.prediction_s, predictor_->sensorRateHz());
  (void)predictor_->predict(map_->grid(), poses, predicted_grid_);
  return mapping::MapSnapshot::build(predicted_grid_, map_->distanceField().unknownPolicy(), map_->tSampleNs(),
                                     ++predicted_seq_);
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
  if (mission_.nmpc.known_space && !map_->grid().empty()) {
    known_field.emplace(planning::knownSpaceField(map_->grid(), est.value.x.segment<2>(core::sx::kPos),
                                                  mission_.nmpc.known_space_footprint_m));
    req.known_field = &*known_field;
  }
  req.previous = last_.get();
  req.command.policy = in_use_ ? in_use_.get() : nullptr;
  req.command.held_input = mission_.trim.u;
  req.command.limits = mission_.input_limits;
  req.command.control_period_s = 1.0 / mission_.task("control").rateHz();
  req.budget_clock = budget_clock_;
  req.timing_clock = &timing_clock_;

  auto result = std::make_unique<planning::PlanResult>(planner_.plan(req));
  auto rec = std::make_shared<PlanRecord>();
  rec->header = {est.value.header.t_sample_ns, 0, result->seq};
  rec->feasible = result->feasible;
  rec->solve_ms = result->timings.transcription_ms;
  rec->cycle_ms = result->timings.total_ms;
  rec->max_defect = result->transcription.max_defect;
  rec->max_obstacle_violation_m = result->transcription.max_violation_m;
  rec->rrt_ms = result->timings.rrt_ms;
  rec->rrt_reused = result->rrt_reused;
  rec->start_W = result->start_state.head<3>();
  rec->horizon_W = result->horizon.p_W;
  rec->horizon_speed_mps = result->horizon.v_W.norm();
  rec->horizon_rule = planning::horizonRuleName(result->horizon.rule);
  rec->iterations = result->transcription.iterations;
  if (result->transcription.al_rounds > 0) rec->seed = result->transcription.warm_started ? "warm" : "cold";
  rec->failure = result->failure;
  rec->rrt_path = result->rrt_path;
  rec->smoothed_path = result->smoothed_samples;
  if (result->feasible) rec->trajectory = result->trajectory;
  pending_record_ = std::move(rec);
  if (result->feasible) {
    tracked_ = result->trajectory;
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
