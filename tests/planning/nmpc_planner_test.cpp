#include "aerobat/planning/nmpc_planner.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/model/integrator.hpp"
#include "aerobat/planning/known_space.hpp"
#include "stepping_clock.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;
namespace sx = core::sx;

model::AirframeParams edge540() {
  const char* env = std::getenv("AEROBAT_SOURCE_DIR");
  const std::filesystem::path root =
      env ? std::filesystem::path(env) : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
  return model::loadAirframe(root / "config/airframes/edge540.yaml");
}

/// 20 m × 15 m at 0.1 m, all wall except an L corridor 3 m wide: a horizontal leg
/// x ∈ [1, 16], y ∈ [1, 4] and a vertical leg x ∈ [13, 16], y ∈ [1, 14].
OccupancyGrid2D lCorridor() {
  OccupancyGrid2D grid(200, 150, 0.1, Eigen::Vector2d::Zero(), CellState::kOccupied);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      const bool leg1 = p.x() > 1.0 && p.x() < 16.0 && p.y() > 1.0 && p.y() < 4.0;
      const bool leg2 = p.x() > 13.0 && p.x() < 16.0 && p.y() > 1.0 && p.y() < 14.0;
      if (leg1 || leg2) grid.set(c, r, CellState::kFree);
    }
  }
  return grid;
}

/// The L corridor as mapped up to y = 5.5 m of its second leg: unknown beyond.
OccupancyGrid2D lCorridorSeenToFiveAndAHalf() {
  OccupancyGrid2D grid = lCorridor();
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      if (grid.cellCenter(c, r).y() > 5.5) grid.set(c, r, CellState::kUnknown);
    }
  }
  return grid;
}

/// No budget clock is passed in these tests: iteration caps alone end the solves (the
/// default wall-clock caps do nothing without a clock), so results are bit-identical.
NmpcOptions deterministicOptions() {
  NmpcOptions o;
  o.geometry.rrt.max_iterations = 5000;
  return o;
}

/// deterministicOptions() with the frontier_prediction horizon, planning in known space.
NmpcOptions knownSpaceFrontierOptions() {
  NmpcOptions o = deterministicOptions();
  o.geometry.horizon.method = HorizonMethod::kFrontierPrediction;
  o.known_space = true;
  return o;
}

class NmpcPlannerTest : public ::testing::Test {
 protected:
  model::AirframeParams airframe_ = edge540();
  std::shared_ptr<const mapping::MapSnapshot> map_ =
      mapping::MapSnapshot::build(lCorridor(), mapping::UnknownPolicy::kOccupied, 0, 1);
  model::TrimResult trim_ = model::trimLevelFlight(airframe_, 6.0);
  Eigen::Vector3d goal_{14.5, 12.5, 1.5};

  PlanRequest request(const Eigen::Vector3d& p, double yaw, core::TimeNs t_ns = 0) const {
    PlanRequest r;
    r.t_now_ns = t_ns;
    r.x_now = trim_.stateAt(p, yaw);
    r.command.held_input = trim_.u;
    r.goal_W = goal_;
    r.map = map_;
    return r;
  }

  /// Clearance of every knot and collocation point of a trajectory.
  double minClearance(const core::Trajectory& t) const {
    double d = 1e9;
    for (std::size_t k = 0; k < t.x.size(); ++k) {
      d = std::min(d, map_->distanceField().distance(t.x[k].x(), t.x[k].y()));
      if (k + 1 < t.x.size()) {
        const core::StateVector xc = t.stateAt(t.t_start_ns + core::secondsToNs((k + 0.5) * t.h_s));
        d = std::min(d, map_->distanceField().distance(xc.x(), xc.y()));
      }
    }
    return d;
  }
};

void report(const char* name, const PlanResult& r) {
  std::printf(
      "%s: feasible %d (%s) rrt %s%s, horizon (%.2f, %.2f) t %.2f s, transcription %d rounds / %d it, defect %.2e, "
      "h %.3f s; ms: predict %.2f rrt %.2f smooth %.2f transcription %.2f tvlqr %.2f total %.2f\n",
      name, r.feasible, r.failure.c_str(), rrtStatusName(r.rrt_status), r.rrt_reused ? " (reused)" : "",
      r.horizon.p_W.x(), r.horizon.p_W.y(), r.horizon.t_s, r.transcription.al_rounds, r.transcription.iterations,
      r.transcription.max_defect, r.transcription.h_s, r.timings.predict_ms, r.timings.rrt_ms,
      r.timings.smoothing_ms, r.timings.transcription_ms, r.timings.tvlqr_ms, r.timings.total_ms);
}

TEST_F(NmpcPlannerTest, CycleFromTrimFlightIsFeasibleAndClearOfWalls) {
  NmpcPlanner planner(airframe_, deterministicOptions(), 11);
  const PlanResult r = planner.plan(request({2.5, 2.5, 1.5}, 0.0));
  report("straight", r);
  ASSERT_TRUE(r.feasible) << r.failure;
  ASSERT_TRUE(r.policy.valid());
  EXPECT_EQ(r.policy.seq, r.seq);
  EXPECT_EQ(r.trajectory.t_start_ns, core::secondsToNs(planner.options().latency_s));
  EXPECT_TRUE(r.failure.empty());
  EXPECT_GE(r.rrt_path.size(), 3U);
  EXPECT_FALSE(r.smoothed_samples.empty());
  const double r_obs = planner.options().transcription.obstacle_radius_m;
  EXPECT_EQ(r_obs, 0.55);  // FR23's constraint radius
  EXPECT_GE(minClearance(r.trajectory), r_obs - planner.options().transcription.obstacle_tolerance_m);
  // x_0 is the predicted start, x_N is in the final box around the horizon state.
  EXPECT_LT((r.trajectory.x.front() - r.start_state).cwiseAbs().maxCoeff(), 1e-9);
  const core::StateVector dN = r.trajectory.x.back() - r.x_final;
  const StateBox& box = planner.options().transcription.final_box;
  for (int i = 0; i < core::kStateDim; ++i) EXPECT_LE(std::abs(dN[i]), box[i] + 1e-3) << "component " << i;
}

TEST_F(NmpcPlannerTest, CornerCycleIsFeasibleAndClearOfWalls) {
  NmpcPlanner planner(airframe_, deterministicOptions(), 12);
  const PlanResult r = planner.plan(request({11.0, 2.5, 1.5}, 0.0));
  report("corner", r);
  ASSERT_TRUE(r.feasible) << r.failure;
  EXPECT_GE(minClearance(r.trajectory),
            planner.options().transcription.obstacle_radius_m - planner.options().transcription.obstacle_tolerance_m);
}

TEST_F(NmpcPlannerTest, ACycleAfterAnInfeasibleOnePosesTheRecoveryBox) {
  NmpcOptions on = deterministicOptions();
  on.recovery = true;
  NmpcPlanner planner(airframe_, on, 13);
  const PlanResult first = planner.plan(request({2.5, 2.5, 1.5}, 0.0));
  ASSERT_TRUE(first.feasible) << first.failure;
  EXPECT_FALSE(first.recovery);
  EXPECT_FALSE(first.problem.final_box.has_value());

  // The same cycle after a rejected one (as a planner_infeasible fault leaves it): the recovery
  // box, componentwise the larger of it and the thesis box.
  PlanResult rejected = first;
  rejected.feasible = false;
  PlanRequest req = request({2.5, 2.5, 1.5}, 0.0, core::secondsToNs(0.2));
  req.previous = &rejected;
  const PlanResult next = planner.plan(req);
  EXPECT_TRUE(next.recovery);
  ASSERT_TRUE(next.problem.final_box.has_value());
  const StateBox expected = planner.options().transcription.final_box.cwiseMax(planner.options().recovery_final_box);
  EXPECT_EQ(*next.problem.final_box, expected);
  EXPECT_GT((*next.problem.final_box)[0], planner.options().transcription.final_box[0]);
  ASSERT_TRUE(next.feasible) << next.failure;
  const core::StateVector dN = next.trajectory.x.back() - next.x_final;
  for (int i = 0; i < core::kStateDim; ++i) EXPECT_LE(std::abs(dN[i]), expected[i] + 1e-3) << "component " << i;

  // planner.recovery false (the default): the thesis box after the rejected cycle too.
  NmpcPlanner thesis(airframe_, deterministicOptions(), 13);
  (void)thesis.plan(request({2.5, 2.5, 1.5}, 0.0));
  const PlanResult plain = thesis.plan(req);
  EXPECT_FALSE(plain.recovery);
  EXPECT_FALSE(plain.problem.final_box.has_value());
}

TEST_F(NmpcPlannerTest, PoliciesCarryTheClearestExitHeadingFromTheirEnd) {
  NmpcOptions on = deterministicOptions();
  on.exit.clear_m = 5.0;
  NmpcPlanner planner(airframe_, on, 14);
  const PlanResult r = planner.plan(request({11.0, 2.5, 1.5}, 0.0));
  ASSERT_TRUE(r.feasible) << r.failure;
  const double h = r.policy.exit_heading_rad;
  ASSERT_TRUE(std::isfinite(h));
  // The ray along it is clear for exit_clear_m from the plan's end.
  const core::StateVector& x_end = r.trajectory.x.back();
  const double radius = planner.options().transcription.obstacle_radius_m;
  EXPECT_GE(freeRayLength(map_->distanceField(), x_end.segment<2>(sx::kPos), h, radius, 5.0, 0.1), 5.0);
  EXPECT_LE(std::abs(core::wrapAngle(h - x_end[sx::kEuler + 2])), planner.options().exit.max_turn_rad + 1e-9);

  NmpcPlanner none(airframe_, deterministicOptions(), 14);  // exit_clear_m 0, the default
  const PlanResult n = none.plan(request({11.0, 2.5, 1.5}, 0.0));
  ASSERT_TRUE(n.feasible) << n.failure;
  EXPECT_TRUE(std::isnan(n.policy.exit_heading_rad));
}

TEST_F(NmpcPlannerTest, SameSeedAndInputsGiveIdenticalCycles) {
  NmpcPlanner a(airframe_, deterministicOptions(), 5);
  NmpcPlanner b(airframe_, deterministicOptions(), 5);
  PlanResult prev_a, prev_b;
  for (int cycle = 0; cycle < 3; ++cycle) {
    const core::TimeNs t = cycle * 200 * core::kNsPerMs;
    PlanRequest ra = request({2.5 + 1.2 * cycle, 2.5, 1.5}, 0.0, t);
    PlanRequest rb = ra;
    if (cycle > 0) {
      ra.previous = &prev_a;
      rb.previous = &prev_b;
      ra.command.policy = &prev_a.policy;
      rb.command.policy = &prev_b.policy;
    }
    PlanResult pa = a.plan(ra);
    PlanResult pb = b.plan(rb);
    report("repeat", pa);
    ASSERT_EQ(pa.feasible, pb.feasible);
    ASSERT_EQ(pa.rrt_path.size(), pb.rrt_path.size());
    for (std::size_t i = 0; i < pa.rrt_path.size(); ++i) EXPECT_EQ(pa.rrt_path[i], pb.rrt_path[i]);
    ASSERT_EQ(pa.trajectory.x.size(), pb.trajectory.x.size());
    EXPECT_EQ(pa.trajectory.h_s, pb.trajectory.h_s);
    for (std::size_t k = 0; k < pa.trajectory.x.size(); ++k) {
      EXPECT_EQ(pa.trajectory.x[k], pb.trajectory.x[k]);
      EXPECT_EQ(pa.trajectory.u[k], pb.trajectory.u[k]);
    }
    ASSERT_EQ(pa.policy.gains.size(), pb.policy.gains.size());
    for (std::size_t i = 0; i < pa.policy.gains.size(); ++i) EXPECT_EQ(pa.policy.gains[i], pb.policy.gains[i]);
    EXPECT_EQ(pa.transcription.iterations, pb.transcription.iterations);
    prev_a = std::move(pa);
    prev_b = std::move(pb);
  }
}

/// Receding-horizon flights through the L corridor to within 1 m of the goal (6 RRT seeds):
/// plan every 0.2 s, fly the policy at 100 Hz (model::rk4Step). A second planner with warm
/// starts off gets the same requests. (Warm starts save in the corner and the final
/// approach, not in steady straight flight: docs/benchmarks.md, solver tuning.)
TEST_F(NmpcPlannerTest, ClosedLoopFlightTurnsTheCornerAndWarmStartsSaveIterations) {
  const model::FixedWingDynamics dyn(airframe_);
  NmpcOptions cold_options = deterministicOptions();
  cold_options.transcription.warm_start = false;
  control::InputLimits limits;
  limits.u_min << -airframe_.limits.surface_rate_max_rad_s, airframe_.limits.throttle_min;
  limits.u_max << airframe_.limits.surface_rate_max_rad_s, airframe_.limits.throttle_max;
  int warm_iterations = 0, cold_iterations = 0, cycles = 0, warm_infeasible = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    NmpcPlanner warm(airframe_, deterministicOptions(), seed);
    NmpcPlanner cold(airframe_, cold_options, seed);
    core::StateVector x = trim_.stateAt({2.5, 2.5, 1.5}, 0.0);
    core::TimeNs t = 0;
    PlanResult last;  // last feasible plan: flown, and the warm start
    double min_clearance = 1e9;
    for (int cycle = 0; cycle < 25 && (x.head<2>() - goal_.head<2>()).norm() > 1.0; ++cycle) {
      PlanRequest r = request(x.head<3>(), 0.0, t);
      r.x_now = x;
      if (last.feasible) {
        r.previous = &last;
        r.command.policy = &last.policy;
      }
      PlanResult pw = warm.plan(r);
      const PlanResult pc = cold.plan(r);
      EXPECT_TRUE(pw.transcription.warm_started || !last.feasible);
      EXPECT_FALSE(pc.transcription.warm_started);
      warm_iterations += pw.transcription.iterations;
      cold_iterations += pc.transcription.iterations;
      warm_infeasible += pw.feasible ? 0 : 1;
      ++cycles;
      if (pw.feasible) last = std::move(pw);
      ASSERT_TRUE(last.feasible) << "no plan to fly in cycle " << cycle;
      for (int k = 0; k < 20; ++k) {  // 0.2 s at 100 Hz
        x = model::rk4Step(dyn, x, last.policy.evaluate(t, x, limits), 0.01, 4);
        t += 10 * core::kNsPerMs;
        min_clearance = std::min(min_clearance, map_->distanceField().distance(x.x(), x.y()));
      }
    }
    std::printf("seed %lu: ended %.2f m from the goal, min clearance %.3f m\n", static_cast<unsigned long>(seed),
                (x.head<2>() - goal_.head<2>()).norm(), min_clearance);
    EXPECT_LT((x.head<2>() - goal_.head<2>()).norm(), 1.0) << "seed " << seed;
    // The flown path (not only the knots) keeps the airframe's sphere off the walls, with margin.
    EXPECT_GT(min_clearance, airframe_.collision_radius_m + 0.1) << "seed " << seed;
  }
  std::printf("%d cycles: warm starts %d LM iterations, cold starts %d; %d warm cycles infeasible\n", cycles,
              warm_iterations, cold_iterations, warm_infeasible);
  EXPECT_LT(warm_iterations, cold_iterations);
  EXPECT_LE(warm_infeasible, cycles / 10);
}

/// frontier_prediction (thesis §6.4.3) in known space: the corridor's vertical leg is unknown
/// beyond y = 5.5 in the current map, the RRT is grown in the full (predicted) map. The horizon
/// is where the path crosses the frontier, pushed across it into known space -- not moved back
/// along the path, which round a corner put it next to the vehicle (docs/mapping.md, known
/// space; the seeds in "seeds and figures behind the tests").
TEST_F(NmpcPlannerTest, FrontierIntersectionHorizonIsPushedAcrossTheFrontier) {
  const OccupancyGrid2D current = lCorridorSeenToFiveAndAHalf();
  const Eigen::Vector3d p0{10.0, 2.5, 1.5};
  auto frontiers = std::make_shared<mapping::FrontierSet>(mapping::FrontierSearch().find(current, p0.head<2>()));
  ASSERT_FALSE(frontiers->empty());
  const mapping::DistanceField2D known = knownSpaceField(current, p0.head<2>(), 0.8);
  NmpcOptions o = knownSpaceFrontierOptions();
  NmpcPlanner planner(airframe_, o, 3);
  PlanRequest req = request(p0, 0.0);
  req.current_grid = &current;
  req.frontiers = frontiers;
  req.known_field = &known;
  const PlanResult r = planner.plan(req);
  report("frontier intersection", r);
  ASSERT_EQ(r.horizon.rule, HorizonRule::kFrontierIntersection);
  EXPECT_FALSE(r.horizon.clipped_to_known);
  EXPECT_NEAR(r.horizon.p_W.y(), 5.5, 0.15);  // on the frontier (its cells are the last free row)
  const double need = planner.options().transcription.obstacle_radius_m;
  const Eigen::Vector2d end = r.x_final.head<2>();
  EXPECT_GE(known.distance(end), need);
  EXPECT_LE((end - r.horizon.p_W.head<2>()).norm(), need + 0.1);  // pushed across, no further
  EXPECT_TRUE(r.feasible) << r.failure;
}

/// A sensing gap (a camera blackout): the map of the L corridor's second leg ends in a frontier
/// across it 3 m ahead and stops growing. With the map older than sensing_gap_s the cycle
/// continues the last plan past that frontier, up the middle of the corridor, at the speed
/// the plan ended at, and is feasible (the transcription uses the map, unknown = free); a
/// fresh map, or the option off, plans to the frontier as before. The gap lasts
/// sensing_gap_recovery_s past the last stale map.
TEST_F(NmpcPlannerTest, InASensingGapTheCycleContinuesThePlanPastTheStaleFrontier) {
  const OccupancyGrid2D current = lCorridorSeenToFiveAndAHalf();
  const auto observed = mapping::MapSnapshot::build(current, mapping::UnknownPolicy::kFree, 0, 1);
  const Eigen::Vector3d p0{14.5, 2.0, 1.5};
  const model::TrimResult slow = model::trimLevelFlight(airframe_, 3.0);
  auto frontiers = std::make_shared<mapping::FrontierSet>(mapping::FrontierSearch().find(current, p0.head<2>()));
  ASSERT_FALSE(frontiers->empty());
  const mapping::DistanceField2D known = knownSpaceField(current, p0.head<2>(), 0.8);
  NmpcOptions o = knownSpaceFrontierOptions();
  ASSERT_EQ(o.sensing_gap_s, 0.3);  // the default
  const auto cycle = [&](NmpcPlanner& planner, double t_s, double age_s, const PlanResult* previous) {
    PlanRequest req = request(p0, M_PI / 2, core::secondsToNs(t_s));
    req.x_now = slow.stateAt(p0, M_PI / 2);
    req.command.held_input = slow.u;
    req.map = observed;
    req.current_grid = &current;
    req.frontiers = frontiers;
    req.known_field = &known;
    req.map_age_s = age_s;
    req.previous = previous;
    if (previous != nullptr && previous->feasible) req.last_feasible = &previous->trajectory;
    return planner.plan(req);
  };
  NmpcPlanner planner(airframe_, o, 5);
  const PlanResult fresh = cycle(planner, 0.0, 0.05, nullptr);
  report("fresh map", fresh);
  ASSERT_TRUE(fresh.feasible) << fresh.failure;
  ASSERT_EQ(fresh.horizon.rule, HorizonRule::kFrontierIntersection);
  EXPECT_FALSE(fresh.sensing_gap);
  EXPECT_LT(fresh.horizon.p_W.y(), 5.6);

  const PlanResult gap = cycle(planner, 0.4, 0.45, &fresh);
  report("sensing gap", gap);
  EXPECT_TRUE(gap.sensing_gap);
  EXPECT_EQ(gap.horizon.rule, HorizonRule::kSensingGap);
  EXPECT_STREQ(horizonRuleName(gap.horizon.rule), "sensing_gap");
  EXPECT_GT(gap.horizon.p_W.y(), 6.0) << "past the stale frontier";
  EXPECT_NEAR(gap.horizon.p_W.x(), 14.5, 0.4) << "up the middle of the 3 m corridor";
  const double v_end = fresh.trajectory.x.back().segment<3>(core::sx::kVel).norm();
  EXPECT_LE(gap.horizon.v_W.norm(), std::max(v_end, o.geometry.speed.v_min_mps) + 1e-9);
  ASSERT_TRUE(gap.feasible) << gap.failure;
  double y_max = 0.0;
  for (const auto& x : gap.trajectory.x) y_max = std::max(y_max, x[core::sx::kPos + 1]);
  EXPECT_GT(y_max, 5.8) << "the trajectory leaves the known space";

  // Fresh again 0.2 s after the last stale map: still the gap (recovery 0.5 s); 0.6 s after: not.
  const PlanResult recovering = cycle(planner, 0.6, 0.05, &gap);
  EXPECT_TRUE(recovering.sensing_gap);
  const PlanResult over = cycle(planner, 1.0, 0.05, &recovering);
  EXPECT_FALSE(over.sensing_gap);
  EXPECT_EQ(over.horizon.rule, HorizonRule::kFrontierIntersection);

  NmpcOptions off = o;
  off.sensing_gap_s = 0.0;
  NmpcPlanner without(airframe_, off, 5);
  const PlanResult first = cycle(without, 0.0, 0.05, nullptr);
  ASSERT_TRUE(first.feasible) << first.failure;
  const PlanResult stale = cycle(without, 0.4, 0.45, &first);
  EXPECT_FALSE(stale.sensing_gap);
  EXPECT_EQ(stale.horizon.rule, HorizonRule::kFrontierIntersection);
}

TEST(SensingGapKeys, OnByDefaultAndValidatedNamingTheKey) {
  const core::ConfigNode control = core::ConfigNode::parse("{}", "test");
  const NmpcOptions d = NmpcOptions::fromConfig(core::ConfigNode::parse("{}", "test"), control);
  EXPECT_DOUBLE_EQ(d.sensing_gap_s, 0.3);
  EXPECT_DOUBLE_EQ(d.sensing_gap_extension_m, 6.0);
  EXPECT_DOUBLE_EQ(d.sensing_gap_recovery_s, 0.5);
  EXPECT_NE(d.describe().find("sensing gap after 0.3 s"), std::string::npos) << d.describe();
  const NmpcOptions set = NmpcOptions::fromConfig(
      core::ConfigNode::parse("{sensing_gap_s: 0, sensing_gap_extension_m: 3, sensing_gap_recovery_s: 1}", "test"),
      control);
  EXPECT_DOUBLE_EQ(set.sensing_gap_s, 0.0);
  EXPECT_DOUBLE_EQ(set.sensing_gap_extension_m, 3.0);
  EXPECT_DOUBLE_EQ(set.sensing_gap_recovery_s, 1.0);
  EXPECT_NE(set.describe().find("sensing gap off"), std::string::npos);
  for (const char* bad : {"{sensing_gap_s: -1}", "{sensing_gap_extension_m: 0.1}", "{sensing_gap_recovery_s: 11}"}) {
    try {
      (void)NmpcOptions::fromConfig(core::ConfigNode::parse(bad, "test"), control);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("sensing_gap_"), std::string::npos) << bad << ": " << e.what();
    }
  }
}

/// The caps a lockstep run used to zero in the mission: without a budget clock they do
/// nothing, however small, and the cycle equals one planned with caps 0.
TEST_F(NmpcPlannerTest, WithoutABudgetClockTheWallClockCapsDoNothing) {
  NmpcOptions capped = deterministicOptions();
  capped.geometry.rrt.time_cap_ms = 1e-6;
  capped.transcription.max_solve_ms = 1e-6;
  capped.rrt_attempts = 3;  // and the best-of-N tree budget
  NmpcOptions uncapped = capped;
  uncapped.geometry.rrt.time_cap_ms = 0.0;
  uncapped.transcription.max_solve_ms = 0.0;
  NmpcPlanner a(airframe_, capped, 7);
  NmpcPlanner b(airframe_, uncapped, 7);
  const PlanResult pa = a.plan(request({2.5, 2.5, 1.5}, 0.0));
  const PlanResult pb = b.plan(request({2.5, 2.5, 1.5}, 0.0));
  ASSERT_TRUE(pa.feasible) << pa.failure;
  EXPECT_FALSE(pa.transcription.hit_time_cap);
  ASSERT_EQ(pa.rrt_path.size(), pb.rrt_path.size());
  for (std::size_t i = 0; i < pa.rrt_path.size(); ++i) EXPECT_EQ(pa.rrt_path[i], pb.rrt_path[i]);
  ASSERT_EQ(pa.trajectory.x.size(), pb.trajectory.x.size());
  for (std::size_t k = 0; k < pa.trajectory.x.size(); ++k) EXPECT_EQ(pa.trajectory.x[k], pb.trajectory.x[k]);
  EXPECT_EQ(pa.timings.total_ms, 0.0);  // no timing clock either: nothing was read
}

/// A budget clock that runs fast (1 s per reading) ends the RRT at its first check, so the
/// cycle fails there; with the RRT uncapped it ends the transcription before its first round.
TEST_F(NmpcPlannerTest, ABudgetClockEndsTheSolvesEarly) {
  NmpcOptions o = deterministicOptions();
  o.geometry.rrt.time_cap_ms = 20.0;
  o.transcription.max_solve_ms = 40.0;
  NmpcPlanner rrt_capped(airframe_, o, 7);
  const SteppingClock fast(core::kNsPerSec);
  PlanRequest req = request({2.5, 2.5, 1.5}, 0.0);
  req.budget_clock = &fast;
  const PlanResult r1 = rrt_capped.plan(req);
  EXPECT_FALSE(r1.feasible);
  EXPECT_NE(r1.rrt_status, RrtStatus::kSolved);
  EXPECT_EQ(r1.failure.rfind("rrt:", 0), 0U) << r1.failure;

  o.geometry.rrt.time_cap_ms = 0.0;  // no RRT cap: the tree grows to its iteration cap
  NmpcPlanner transcription_capped(airframe_, o, 7);
  const SteppingClock timing(core::kNsPerMs);
  req.timing_clock = &timing;
  const PlanResult r2 = transcription_capped.plan(req);
  EXPECT_EQ(r2.rrt_status, RrtStatus::kSolved);
  EXPECT_FALSE(r2.feasible);
  EXPECT_TRUE(r2.transcription.hit_time_cap);
  EXPECT_EQ(r2.transcription.al_rounds, 0);
  EXPECT_GT(r2.timings.total_ms, 0.0);  // the timings read the timing clock
}

/// planner.cycle_budget_ms: what the cycle has left of it caps the solve, counted from the
/// request's budget_start_ns. A cycle that has used its budget before the solve (here: the
/// start 1 s back on the budget clock) ends the transcription at its first check, infeasible;
/// with budget to spare the cycle is the one planned without a cycle budget.
TEST_F(NmpcPlannerTest, TheCycleBudgetCapsTheSolveWithWhatTheCycleHasLeft) {
  const core::ConfigNode control = core::ConfigNode::parse("{}", "test");
  EXPECT_DOUBLE_EQ(NmpcOptions::fromConfig(core::ConfigNode::parse("{}", "test"), control).cycle_budget_ms, 0.0);
  EXPECT_DOUBLE_EQ(
      NmpcOptions::fromConfig(core::ConfigNode::parse("{cycle_budget_ms: 40}", "test"), control).cycle_budget_ms,
      40.0);
  try {
    (void)NmpcOptions::fromConfig(core::ConfigNode::parse("{cycle_budget_ms: -1}", "test"), control);
    ADD_FAILURE() << "a negative cycle budget was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle_budget_ms"), std::string::npos) << e.what();
  }

  NmpcOptions o = deterministicOptions();
  o.geometry.rrt.time_cap_ms = 0.0;
  o.transcription.max_solve_ms = 0.0;
  o.cycle_budget_ms = 50.0;
  const SteppingClock clock(core::kNsPerMs);
  PlanRequest req = request({2.5, 2.5, 1.5}, 0.0);
  req.budget_clock = &clock;

  NmpcPlanner spent(airframe_, o, 7);
  req.budget_start_ns = clock.nowNs() - core::kNsPerSec;
  const PlanResult late = spent.plan(req);
  EXPECT_EQ(late.rrt_status, RrtStatus::kSolved);
  EXPECT_FALSE(late.feasible);
  EXPECT_TRUE(late.transcription.hit_time_cap);
  EXPECT_EQ(late.transcription.al_rounds, 0);
  EXPECT_EQ(late.failure.rfind("transcription:", 0), 0U) << late.failure;

  o.cycle_budget_ms = 1e6;
  NmpcPlanner spare(airframe_, o, 7);
  req.budget_start_ns = clock.nowNs();
  const PlanResult in_time = spare.plan(req);
  NmpcOptions off = o;
  off.cycle_budget_ms = 0.0;
  NmpcPlanner unbudgeted(airframe_, off, 7);
  req.budget_start_ns.reset();
  const PlanResult reference = unbudgeted.plan(req);
  ASSERT_TRUE(in_time.feasible) << in_time.failure;
  EXPECT_FALSE(in_time.transcription.hit_time_cap);
  ASSERT_EQ(in_time.trajectory.x.size(), reference.trajectory.x.size());
  for (std::size_t k = 0; k < in_time.trajectory.x.size(); ++k) EXPECT_EQ(in_time.trajectory.x[k], reference.trajectory.x[k]);
}

}  // namespace
}  // namespace aerobat::planning
