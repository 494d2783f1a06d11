#pragma once
/// \file nmpc_planner.hpp
/// One planning cycle of the thesis' direct NMPC (ch. 4), as a plain class with time passed in:
///   1. start state: the estimate simulated forward by the planning latency under the command
///      being applied (§4.1; start_state.hpp);
///   2. RRT from the start position to the goal on the map (§4.1; RrtPlanner);
///   3. G2CBS smoothing and time parametrisation (§4.2; G2cbsSmoother, TimedPath);
///   4. horizon point on the timed path (§4.3, §6.4; the HorizonSelector of planner.horizon);
///   5. direct transcription from the start state to the horizon state (§4.3, eq. 4.1–4.2);
///   6. TVLQR gains along the result (§4.4, eq. 4.3–4.4).
/// An infeasible cycle returns feasible = false and no policy: the caller keeps flying the
/// previous policy and raises an event (DESIGN.md §7).
///
/// The horizon state x_f (centre of the final box): position = horizon point (moved out along
/// the distance-field gradient when it sits closer than r to a wall — the smoothed path cuts
/// corners — so the box is reachable); yaw = heading of the horizon velocity; roll 0; pitch,
/// v_B, deflections and thrust from level trim at the horizon speed (clamped to the airframe's
/// speed range; trims are tabulated at construction); ω = 0. The thesis' δ_f then frees the
/// pitch (±1 rad), v_B (±3, ±3, ±0.5 m/s) and actuators (±100).
///
/// Start time: t_now + latency_s; when warm starting, moved forward (by less than one knot
/// spacing h) onto the previous trajectory's knot grid, so the warm start shifts its knots
/// exactly instead of resampling them (resampling a zero-cost solution, whose inputs are free
/// to be rough, between knots breaks the collocation of the actuator states). The start state
/// is predicted over that longer interval; the controller keeps tracking the previous plan
/// until the new one starts.
///
/// RRT fast path (reuse_rrt_path): when the previous cycle's RRT reached the same goal and its
/// remaining waypoints — from the first one not yet passed, joined to the new start — still
/// pass the RRT's validity test on the current map (sampled at half the edge-checking step),
/// that path is reused and no RRT is grown (PlanResult::rrt_reused; the thesis regrows the
/// RRT every cycle: set reuse_rrt_path false for that). A start closer to a wall than the RRT
/// clearance is moved out along the gradient for the RRT (the real start is kept as the
/// path's first point), so a vehicle that drifted near a wall still gets a plan.
///
/// Best of N (rrt_attempts > 1): an RRT is a random first solution, not a short one. In a
/// known map every solution follows the corridors, but in an observed map where unknown space
/// counts as free the tree leaves the known pocket through whichever frontier it samples
/// first — backwards through the unseen space behind the start, or into a dead-end side
/// branch — and the fast path then keeps that choice. Growing N trees and keeping the shortest
/// solved path (then the approximate one closest to the goal) picks the exit that leads on.
/// Through unknown space every exit looks about as short (straight lines through unseen
/// rock), so the comparison weights the unknown stretches (rrt_unknown_weight): of two ways
/// on, the one that runs longer through space already seen free wins. With a budget clock
/// (PlanRequest::budget_clock, real time) and rrt_time_cap_ms > 0 a further tree starts only
/// while the trees so far took less than that cap, so the phase stays under about twice one
/// tree's cap.
///
/// Known space (PlanRequest::known_field, the frontier methods): the RRT still plans through
/// unknown space as free — it only chooses the way on and so the frontier — but the
/// transcription, its end box and the horizon point live in the known-space field.
///
/// Time budgets: the planner reads no clock of its own. The wall-clock caps (rrt_time_cap_ms,
/// max_solve_ms, the best-of-N tree budget) apply only with PlanRequest::budget_clock, the
/// per-phase timings read PlanRequest::timing_clock. Determinism: the RRT draws from its own
/// stream of the run seed; without a budget clock (what lockstep passes) iteration caps alone
/// end every solve, and the same sequence of requests to planners built with the same seed
/// gives bit-identical results (the per-phase timings aside).
/// Thread safety: one instance per planning task, called from that task's thread only.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/control/tvlqr.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/core/trajectory.hpp"
#include "aerobat/core/wall_clock.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/trim.hpp"
#include "aerobat/planning/direct_transcription.hpp"
#include "aerobat/planning/exit_heading.hpp"
#include "aerobat/planning/transcription_solver.hpp"
#include "aerobat/planning/frontier_choice.hpp"
#include "aerobat/planning/g2cbs_smoother.hpp"
#include "aerobat/planning/horizon_frontier_options.hpp"
#include "aerobat/planning/horizon_selector.hpp"
#include "aerobat/planning/path_timed.hpp"
#include "aerobat/planning/planning_options.hpp"
#include "aerobat/planning/rrt_planner.hpp"
#include "aerobat/planning/start_state.hpp"
#include "aerobat/planning/transcription_options.hpp"

namespace aerobat::planning {

struct NmpcOptions {
  PlanningOptions geometry;            ///< RRT, smoothing, speed map, horizon (planner: keys)
  TranscriptionOptions transcription;  ///< direct transcription (planner: keys)
  control::TvlqrOptions tvlqr;         ///< gains (control: keys)
  FrontierHorizonOptions frontier;     ///< frontier horizon selectors (set by the caller; not read here)
  double latency_s = 0.02;        ///< planner.latency_s: start-state prediction (thesis §4.1: 0.02 s)
  bool reuse_rrt_path = true;     ///< planner.reuse_rrt_path: the RRT fast path above
  /// planner.rrt_attempts: RRTs grown when a new path is needed; the shortest solved one is
  /// kept (best of N, see findPath). 1 = the thesis' single RRT.
  int rrt_attempts = 1;
  /// planner.rrt_unknown_weight: in the best-of-N comparison, a metre of path over unknown
  /// cells counts this many metres (1 = plain length).
  double rrt_unknown_weight = 1.0;
  /// planner.known_space: build PlanRequest::known_field (the planning task does) so the
  /// trajectory stays in known free space. Default: on for the frontier horizon methods (the
  /// thesis' point of them, §6.4.1), off for `time`.
  bool known_space = false;
  /// planner.known_space_footprint_m: unknown cells this close to the vehicle count as free
  /// in the known-space field (see known_space.hpp).
  double known_space_footprint_m = 0.8;
  /// planner.goal_free_radius_m (0: off): in an observed map the planning task counts the
  /// unknown cells this close to the goal as free, before the frontier search, the chooser and
  /// the known-space field see the map. The goal is free space by the mission's definition;
  /// the goal becomes reachable (the horizon the goal) once the map reaches the disc, that much
  /// earlier (docs/results.md, the goal approach).
  double goal_free_radius_m = 0.0;
  /// planner.known_space_dilation_m (0: off): unknown cells within this distance of a known
  /// free cell count as free in the known-space field (known_space.hpp, withFreeDilation).
  /// With a 60° fan an open room is seen as a wedge with shadows behind its pillars, and with
  /// unknown = obstacle the turn to a side exit runs through cells the fan has not swept:
  /// every plan to it is infeasible and the vehicle flies on into the wall (docs/worlds.md,
  /// fixing the open-room class).
  double known_space_dilation_m = 0.0;
  /// planner.known_space_dilation_open_m: the dilation applies only while the vehicle is at
  /// least this far from every wall seen (open space, wider than a corridor; 0: everywhere).
  /// In a corridor the same dilation lets a plan turn into a dead-end side branch whose
  /// inner corner the sensor has not seen, which unknown = obstacle kept it out of.
  double known_space_dilation_open_m = 2.0;
  /// The dilation for a vehicle `clearance_m` from the nearest wall seen (0: none).
  [[nodiscard]] double knownSpaceDilation(double clearance_m) const noexcept {
    return clearance_m >= known_space_dilation_open_m ? known_space_dilation_m : 0.0;
  }
  /// planner.frontier_choice: how a frontier method picks its frontier. `rrt` (thesis
  /// Algorithm 3): the first frontier the RRT to the goal crosses. `cost` (default for the
  /// frontier methods): the FrontierChooser's least-cost group, with hysteresis; the RRT is
  /// grown to its target cell (frontier_choice.hpp).
  bool frontier_cost_choice = false;
  /// planner.recovery: a cycle that follows an infeasible one (the previous cycle's plan was
  /// rejected, or an injected planner_infeasible fault discarded it) widens δ_f to
  /// recovery_final_box (componentwise the larger of it and the final or goal box). After a
  /// few cycles without a plan the vehicle has flown its last policy out — it ends at the
  /// frontier, slow and turning, often in a corner — and from there the thesis box (the
  /// horizon point ±0.1 m at the path's heading ±0.1 rad) asks for more than the vehicle can
  /// do: every solve fails until it meets the wall. The wider box is meant to be one it can
  /// reach. Off by default: on the fault campaign it changed successes only within noise
  /// (docs/usage.md, after the planner failed).
  bool recovery = false;
  StateBox recovery_final_box = recoveryFinalBox();  ///< planner.recovery_final_box (16 half-widths)
  /// planner.exit_clear_m, planner.exit_max_turn_rad: the exit heading every policy carries
  /// for the hold that may follow it (exit_heading.hpp; exit_clear_m 0 = none).
  ExitHeadingOptions exit;
  /// planner.sensing_gap_s (frontier methods; 0 = off): a map whose newest sensor data is
  /// older than this at the cycle (PlanRequest::map_age_s: a camera blackout, a LIDAR
  /// dropout) has a stale frontier, and the vehicle, which cannot stop, reaches it within
  /// the gap: every plan to it then ends at or behind the vehicle and fails. In a sensing
  /// gap the cycle dead-reckons instead: its path is the newest feasible plan's trajectory
  /// from the start on, continued straight for sensing_gap_extension_m out through the
  /// middle of the frontier that plan ended at, along the corridor's way on
  /// (sensing_gap.hpp; without a frontier there, along the plan's final heading), cut where
  /// it would leave the RRT's clearance in the map (unknown = free). The horizon is the time
  /// horizon on it (frontier_max_horizon_s, rule sensing_gap, at the speed that plan ended
  /// at), and the transcription uses the map's field, not the known-space one. Later gap
  /// cycles keep the first one's direction; normal planning resumes sensing_gap_recovery_s
  /// after the last stale map (docs/usage.md, Sensing gaps).
  double sensing_gap_s = 0.3;
  double sensing_gap_extension_m = 6.0;  ///< planner.sensing_gap_extension_m
  /// planner.sensing_gap_recovery_s: the gap lasts this long past the last stale map (the
  /// vehicle is left in a pocket of unknown space with frontiers beside and behind it until
  /// the sensor has swept the space round it again).
  double sensing_gap_recovery_s = 0.5;
  /// planner.cycle_budget_ms (0 = off): with a budget clock (real time, `--exec-time
  /// measured`), the transcription may run only until the cycle has used this long since
  /// PlanRequest::budget_start_ns (TranscriptionProblem::max_solve_ms, beside
  /// max_solve_ms), so a cycle whose RRT or map work ran long still ends near the budget;
  /// a solve left nothing gets 1 µs and ends infeasible at its first check. Set it some ms
  /// below the planning deadline: the TVLQR gains and the output follow the solve.
  double cycle_budget_ms = 0.0;
  bool altitude_band = false;     ///< planner.altitude_band: keep the trajectory in [z_min_m, z_max_m] too
  double goal_tolerance_m = 0.5;  ///< the path's end counts as the goal within this (mission goal)
  double control_period_s = 0.01;  ///< control task period (its rate), for the start prediction

  /// `latency_s`, `reuse_rrt_path`, `altitude_band`, `recovery`, `recovery_final_box`,
  /// `exit_clear_m`, `exit_max_turn_rad` (and the known-space and RRT keys above) plus PlanningOptions and
  /// TranscriptionOptions from the mission's `planner:` node, TvlqrOptions from `control:`.
  /// goal_tolerance_m and control_period_s are the mission's / task's: set them after.
  static NmpcOptions fromConfig(const core::ConfigNode& planner, const core::ConfigNode& control);
  [[nodiscard]] std::string describe() const;
};

/// Time of each phase of one cycle on PlanRequest::timing_clock, ms (0 without one;
/// statistics only, nothing branches on them).
struct PlanTimings {
  double predict_ms = 0.0;
  double rrt_ms = 0.0;
  double smoothing_ms = 0.0;  ///< G2CBS + time parametrisation + horizon selection
  double transcription_ms = 0.0;
  double tvlqr_ms = 0.0;
  double total_ms = 0.0;
};

struct PlanResult {
  bool feasible = false;         ///< trajectory feasible and policy valid
  std::uint64_t seq = 0;         ///< cycle counter of this planner (also policy.seq)
  core::TimeNs t_plan_ns = 0;    ///< cycle time t_now
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  core::StateVector start_state = core::StateVector::Zero();  ///< predicted x at trajectory start
  core::Trajectory trajectory;   ///< transcription result (its best iterate when infeasible)
  control::TvlqrPolicy policy;   ///< valid() only when feasible
  std::vector<Eigen::Vector3d> rrt_path;         ///< RRT waypoints (start first)
  RrtStatus rrt_status = RrtStatus::kFailed;
  bool rrt_reused = false;                       ///< fast path: previous cycle's path reused
  /// frontier_choice cost: the chosen group and the RRT's target (else group kNoGroup and
  /// the RRT went to the goal).
  std::optional<FrontierChoice> frontier_choice;
  std::vector<Eigen::Vector3d> smoothed_samples;  ///< smoothed path, every ~0.2 m
  HorizonPoint horizon;
  core::StateVector x_final = core::StateVector::Zero();  ///< centre of the final box
  /// The transcription problem as posed, for replay and tools; `field` is null (point it at
  /// the map's distance field to solve it again).
  TranscriptionProblem problem;
  TranscriptionStats transcription;
  control::TvlqrStats tvlqr;
  PlanTimings timings;
  std::string failure;  ///< why the cycle is infeasible (empty when feasible)
  bool recovery = false;  ///< the transcription posed the recovery box (NmpcOptions::recovery)
  /// The cycle dead-reckoned through a sensing gap (NmpcOptions::sensing_gap_s): rrt_path is
  /// the continued trajectory, no RRT was grown and no frontier chosen.
  bool sensing_gap = false;
};

/// One planning cycle's inputs.
struct PlanRequest {
  core::TimeNs t_now_ns = 0;
  core::StateVector x_now = core::StateVector::Zero();  ///< state estimate at t_now
  /// What the controller applies until the new plan takes over (its control_period_s is
  /// replaced by NmpcOptions::control_period_s).
  CommandModel command;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::shared_ptr<const mapping::MapSnapshot> map;
  const PlanResult* previous = nullptr;  ///< last cycle's result: warm start, RRT fast path
  /// Age of the newest sensor data folded into `map` at t_now, s (observed maps; 0 for a
  /// known map or when unknown): the sensing-gap test (NmpcOptions::sensing_gap_s).
  double map_age_s = 0.0;
  /// The newest feasible plan's trajectory (null: none yet), which a sensing-gap cycle
  /// continues. Must outlive plan().
  const core::Trajectory* last_feasible = nullptr;
  /// For the frontier horizon selectors (see HorizonContext): the current observed grid when
  /// `map` is a predicted one, and this cycle's frontier groups (null: they search).
  const mapping::OccupancyGrid2D* current_grid = nullptr;
  std::shared_ptr<const mapping::FrontierSet> frontiers;
  /// Known-space obstacle field (knownSpaceField(): unknown = obstacle) for the frontier
  /// methods. When set, the transcription's obstacle constraint and the horizon state use it
  /// instead of `map`'s field, and a time-horizon point on the path that lies outside known
  /// free space is moved back along the path to the last point at least r inside it (a point
  /// on a frontier is pushed across the frontier instead, by the horizon state), so the
  /// trajectory stays where the sensor has seen free space (thesis §6.4.1). The RRT keeps
  /// `map`'s field. Null: `map`'s field throughout. Must outlive plan().
  const mapping::DistanceField2D* known_field = nullptr;
  /// Features of the visibility cost (world frame, newest first; transcription.visibility):
  /// null or empty = none, and the cost has nothing to add. Copied into PlanResult::problem
  /// whether the cost is on or not (recorded problems replay both ways).
  std::shared_ptr<const std::vector<Eigen::Vector3d>> features;
  /// The budget clock's reading when the cycle began (the planning task's step start; none:
  /// at plan()'s entry): NmpcOptions::cycle_budget_ms counts from it.
  std::optional<core::TimeNs> budget_start_ns;
  /// The clock the wall-clock caps run on (rrt_time_cap_ms, max_solve_ms, the best-of-N
  /// budget): real time passes one; null (lockstep) = no wall-clock caps, only iteration caps.
  const core::WallClock* budget_clock = nullptr;
  /// The clock PlanResult::timings read; null = timings 0. Never decides anything.
  const core::WallClock* timing_clock = nullptr;
};

class NmpcPlanner {
 public:
  /// Tabulates level trims over the airframe's speed range (a few Ceres solves). `seed` is the
  /// run seed (the RRT draws its own stream from it). Throws core::ConfigError for bad options.
  NmpcPlanner(const model::AirframeParams& airframe, const NmpcOptions& options, std::uint64_t seed);
  ~NmpcPlanner();
  NmpcPlanner(const NmpcPlanner&) = delete;
  NmpcPlanner& operator=(const NmpcPlanner&) = delete;

  /// Run one cycle.
  [[nodiscard]] PlanResult plan(const PlanRequest& request);

  [[nodiscard]] const NmpcOptions& options() const noexcept { return options_; }
  [[nodiscard]] const model::FixedWingDynamics& dynamics() const noexcept { return dynamics_; }
  /// The horizon state for a horizon point (public for tests and tools).
  [[nodiscard]] core::StateVector horizonState(const HorizonPoint& horizon, const core::StateVector& start,
                                               const mapping::DistanceField2D* field) const;

 private:
  /// Level trim at `speed_mps`, interpolated in the table (clamped to its range).
  [[nodiscard]] model::TrimResult trimAt(double speed_mps) const;
  /// Step 2: res.rrt_path (reused or grown) and res.rrt_status; the failure, or empty.
  [[nodiscard]] std::string findPath(const PlanRequest& request, PlanResult& res);
  /// Steps 3–4: the timed smoothed path; fills res.smoothed_samples, horizon and x_final.
  [[nodiscard]] TimedPath smoothAndSelect(const PlanRequest& request, PlanResult& res);
  /// The reusable part of the previous path joined to `start`, or empty.
  [[nodiscard]] std::vector<Eigen::Vector3d> reusablePath(const PlanRequest& request,
                                                          const Eigen::Vector3d& start) const;
  /// This cycle is in a sensing gap (NmpcOptions::sensing_gap_s): its map is older than
  /// sensing_gap_s, or one was within sensing_gap_recovery_s before. Notes a stale map's time.
  [[nodiscard]] bool updateSensingGap(const PlanRequest& request);
  /// The sensing-gap path (NmpcOptions::sensing_gap_s) from `start`, or empty when there is
  /// no gap, no feasible plan to continue, or it runs into a wall.
  [[nodiscard]] std::vector<Eigen::Vector3d> sensingGapPath(const PlanRequest& request,
                                                            const Eigen::Vector3d& start) const;
  /// The obstacle field of the transcription and the horizon state: the known-space field
  /// when the request has one (and the cycle is not in a sensing gap), else the map's.
  [[nodiscard]] static const mapping::DistanceField2D* obstacleField(const PlanRequest& request,
                                                                      const PlanResult& res);
  /// t_now + latency, moved forward to the previous trajectory's next knot when warm starting.
  [[nodiscard]] core::TimeNs startTime(core::TimeNs t_now_ns, const core::Trajectory* previous) const;
  /// Move an on-path horizon point that lies closer than r to the known field's obstacles
  /// back along `path` to the last sample at least r (plus a margin) inside known space.
  void clipToKnownSpace(const TimedPath& path, const mapping::DistanceField2D& known, HorizonPoint& hp) const;
  [[nodiscard]] bool segmentValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const mapping::DistanceField2D& field) const;

  NmpcOptions options_;
  model::FixedWingDynamics dynamics_;
  RrtPlanner rrt_;
  G2cbsSmoother smoother_;
  std::unique_ptr<HorizonSelector> horizon_;
  std::unique_ptr<TranscriptionSolver> transcription_;  ///< the backend options.transcription.solver names
  control::TvlqrSolver tvlqr_;
  std::vector<model::TrimResult> trims_;  ///< ascending speed
  FrontierChooser chooser_;
  std::uint64_t seq_ = 0;
  core::TimeNs last_stale_ns_ = -1;  ///< the last cycle whose map was older than sensing_gap_s
};

}  // namespace aerobat::planning
