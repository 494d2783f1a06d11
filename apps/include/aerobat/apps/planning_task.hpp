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
///
/// Observed maps (thesis ch. 6): with a frontier horizon (planner.horizon frontier_midpoint /
/// frontier_prediction) the task runs the frontier search (Algorithm 2) once per cycle on the
/// current snapshot from the vehicle's estimated position and hands the groups to the
/// selector. With planner.prediction_s > 0 (any horizon method) it builds the perfect map
/// prediction of §6.4.2: the sensor simulated forward by prediction_s along the trajectory
/// being tracked (or, before the first plan, straight ahead at the estimated velocity) against
/// the *true world*, merged into a copy of the current grid; the RRT, the time horizon and the
/// transcription then use the predicted map, the frontier selectors the current map's
/// frontiers (§6.4.3). With planner.known_space (default for the frontier methods) the task
/// also builds, once per cycle, the current map's known-space field (unknown = obstacle, the
/// vehicle's footprint free; planning/known_space.hpp) for the transcription, so frontier
/// trajectories stay in space the sensor has seen free. In an observed map the request
/// carries the map's age and the newest feasible trajectory, for the planner's sensing-gap
/// dead reckoning (NmpcOptions::sensing_gap_s). Holding the true world in the planning task exists only for this
/// experiment (the thesis' stand-in for a learned map predictor); nothing else here reads it.

#include <memory>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/planner_faults.hpp"
#include "aerobat/core/wall_clock.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_predictor.hpp"
#include "aerobat/mapping/true_world_view.hpp"
#include "aerobat/middleware/clock.hpp"
#include "aerobat/middleware/task.hpp"
#include "aerobat/planning/nmpc_planner.hpp"

namespace aerobat::apps {

class PlanningTask final : public middleware::Task {
 public:
  struct Options {
    model::AirframeParams airframe;
    planning::NmpcOptions nmpc;
    unsigned long seed = 1;
    Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
    double prediction_s = 0.0;  ///< perfect map prediction horizon, s (0 = none)
    /// The map is built from the sensors (map: observed): the cycle passes its age, the time
    /// since the newest sensor data in it, to the planner's sensing-gap test.
    bool observed_map = false;
    /// The true world the predictor reads (the app's view of the sim); null unless prediction_s > 0.
    std::unique_ptr<mapping::TrueWorldView> true_world;
    /// The perfect map predictor over `true_world` (thesis §6.4.2); null unless prediction_s > 0.
    std::unique_ptr<mapping::MapPredictor> predictor;
    /// The clock the planner's wall-clock caps run on (real time); null (lockstep) = iteration
    /// caps only, so a seed gives bit-identical runs. Must outlive the task.
    const core::WallClock* budget_clock = nullptr;
    core::InputVector u_trim = core::InputVector::Zero();  ///< the held input before the first policy
    control::InputLimits input_limits;
    double control_period_s = 0.01;
    bool record_problems = false;  ///< attach each cycle's problem to its PlanRecord (problem_log.hpp)
    /// Injected faults; only planner_infeasible acts here (planner_faults.hpp).
    std::vector<core::FaultSpec> faults;
  };
  struct Ports {
    middleware::MailboxReader<MapPtr> map;
    middleware::MailboxReader<EstimateMsg> estimate;
    middleware::MailboxReader<FeatureMapPtr> features;  ///< the visibility cost's features (when on)
    middleware::MailboxWriter<PolicyPtr> policy;
    middleware::QueueWriter<PlanPtr, 256> log;
    EventWriter events;
  };
  PlanningTask(const middleware::TaskConfig& config, Options options, Ports ports);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  /// Ends a planner_infeasible fault still active (its `fault` end event).
  void finish() override;

 private:
  /// The planning map for this cycle: the current snapshot or its prediction.
  [[nodiscard]] MapPtr predictedMap(const EstimateMsg& estimate, core::TimeNs t_now_ns);
  /// `map` with the unknown cells within planner.goal_free_radius_m of the goal set free (an
  /// observed map only; `map` itself when the option is off or nothing would change).
  [[nodiscard]] MapPtr withGoalFree(MapPtr map) const;
  /// What the cycle did, for telemetry.
  [[nodiscard]] std::shared_ptr<PlanRecord> record(const planning::PlanResult& result, const EstimateMsg& est,
                                                    double map_age_s) const;
  /// The cycle's problem and its field's source, for --record-problems (before last_ moves on:
  /// its trajectory was the warm start).
  [[nodiscard]] std::shared_ptr<RecordedProblem> recordedProblem(const planning::PlanResult& result,
                                                                 const MapPtr& planning_map, bool known_space,
                                                                 const EstimateMsg& est, core::TimeNs t_plan_ns) const;

  Options o_;
  Ports ports_;
  planning::NmpcPlanner planner_;
  middleware::MonotonicClock timing_clock_;  ///< the per-phase timings of the plan log
  MapPtr map_;
  std::unique_ptr<planning::PlanResult> last_;  ///< previous cycle (warm start)
  PolicyPtr in_use_;                             ///< newest policy handed to control
  std::shared_ptr<PlanRecord> pending_record_;
  PolicyPtr pending_policy_;
  std::uint64_t cycle_ = 0;
  core::TimeNs t_last_release_ns_ = 0;
  PlannerFaults faults_;
  PlannerFaults::Report report_;

  // Observed-map additions (thesis §6.3–6.4).
  bool frontier_horizon_ = false;
  mapping::FrontierSearch frontier_search_;
  mapping::OccupancyGrid2D predicted_grid_;
  core::Trajectory tracked_;  ///< trajectory of the newest feasible plan (empty before it)
  std::uint64_t predicted_seq_ = 0;
};

}  // namespace aerobat::apps
