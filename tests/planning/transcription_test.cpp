#include "aerobat/planning/direct_transcription.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/integrator.hpp"
#include "aerobat/model/trim.hpp"
#include "stepping_clock.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;
namespace sx = core::sx;
namespace su = core::su;

constexpr double kPi = 3.14159265358979323846;

model::AirframeParams edge540() {
  const char* env = std::getenv("AEROBAT_SOURCE_DIR");
  const std::filesystem::path root =
      env ? std::filesystem::path(env) : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
  return model::loadAirframe(root / "config/airframes/edge540.yaml");
}

/// 40 m × 20 m of free space (the map edge is a wall, ≥ 8 m away from the problems below).
std::shared_ptr<const mapping::MapSnapshot> openMap() {
  return mapping::MapSnapshot::build(OccupancyGrid2D(400, 200, 0.1, Eigen::Vector2d::Zero(), CellState::kFree),
                                     mapping::UnknownPolicy::kFree, 0, 1);
}

/// The open map with a wall x ∈ [10, 12] across the whole height.
std::shared_ptr<const mapping::MapSnapshot> wallMap() {
  OccupancyGrid2D g(400, 200, 0.1, Eigen::Vector2d::Zero(), CellState::kFree);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 100; c < 120; ++c) g.set(c, r, CellState::kOccupied);
  }
  return mapping::MapSnapshot::build(std::move(g), mapping::UnknownPolicy::kFree, 0, 1);
}

/// HS defects recomputed from the returned knots alone (thesis eq. 4.1–4.2), scaled.
double maxScaledDefect(const model::FixedWingDynamics& dyn, const core::Trajectory& t, const StateBox& scale) {
  double worst = 0.0;
  for (int k = 0; k < t.intervals(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const core::StateVector f0 = dyn.derivative<double>(t.x[i], t.u[i]);
    const core::StateVector f1 = dyn.derivative<double>(t.x[i + 1], t.u[i + 1]);
    const core::StateVector xc = 0.5 * (t.x[i] + t.x[i + 1]) + t.h_s / 8.0 * (f0 - f1);
    const core::InputVector uc = 0.5 * (t.u[i] + t.u[i + 1]);
    const core::StateVector fc = dyn.derivative<double>(xc, uc);
    const core::StateVector d = t.x[i] - t.x[i + 1] + t.h_s / 6.0 * (f0 + 4.0 * fc + f1);
    worst = std::max(worst, d.cwiseQuotient(scale).cwiseAbs().maxCoeff());
  }
  return worst;
}

/// The trajectory's inputs (first-order hold) integrated with model::rk4Step at 1 ms.
core::StateVector integrate(const model::FixedWingDynamics& dyn, const core::Trajectory& t) {
  core::StateVector x = t.x.front();
  const int steps = static_cast<int>(std::lround(t.durationS() / 1e-3));
  const double dt = t.durationS() / steps;
  for (int i = 0; i < steps; ++i) {
    const core::TimeNs tm = t.t_start_ns + core::secondsToNs((i + 0.5) * dt);
    x = model::rk4Step(dyn, x, t.inputAt(tm), dt, 1);
  }
  return x;
}

class TranscriptionTest : public ::testing::Test {
 protected:
  model::AirframeParams airframe_ = edge540();
  model::FixedWingDynamics dyn_{airframe_};
  model::TrimResult trim6_ = model::trimLevelFlight(airframe_, 6.0);
  model::TrimResult trim5_ = model::trimLevelFlight(airframe_, 5.0);
  std::shared_ptr<const mapping::MapSnapshot> open_ = openMap();
  TranscriptionOptions options_;  // thesis defaults

  /// Start trimmed at 6 m/s at (5, 10, 1.5) heading +x, final box around `p_f`, heading `yaw_f`.
  TranscriptionProblem problem(const Eigen::Vector3d& p_f, double yaw_f, const mapping::MapSnapshot& map) const {
    TranscriptionProblem p;
    p.t_start_ns = core::kNsPerSec;
    p.x_initial = trim6_.stateAt(Eigen::Vector3d(5, 10, 1.5), 0.0);
    p.x_final = trim6_.stateAt(p_f, yaw_f);
    p.u_guess = trim6_.u;
    p.field = &map.distanceField();
    return p;
  }
};

TEST_F(TranscriptionTest, StraightFlightIsFeasibleAndDynamicallyConsistent) {
  DirectTranscription dt(dyn_, options_);
  TranscriptionProblem p = problem({11, 10, 1.5}, 0.0, *open_);
  // With the exact duration the straight-line seed would already be the trim solution: seed a
  // wrong duration (1.3 s for 6 m at 6 m/s) so the solver has to work.
  p.guide_duration_s = 1.3;
  const TranscriptionResult r = dt.solve(p);
  ASSERT_TRUE(r.feasible) << r.stats.message;
  const core::Trajectory& t = r.trajectory;
  EXPECT_TRUE(t.feasible);
  ASSERT_EQ(t.intervals(), options_.knots);
  EXPECT_EQ(t.t_start_ns, p.t_start_ns);
  EXPECT_GT(r.stats.iterations, 0);
  EXPECT_LE(r.stats.max_defect, options_.defect_tolerance);
  EXPECT_LE(r.stats.max_violation_m, options_.obstacle_tolerance_m);

  // Defects recomputed independently from the knots.
  const double defect = maxScaledDefect(dyn_, t, options_.defect_scale);
  EXPECT_LE(defect, options_.defect_tolerance);
  EXPECT_NEAR(defect, r.stats.max_defect, 1e-12);
  for (std::size_t k = 0; k < t.x.size(); ++k) {
    EXPECT_LT((t.xdot[k] - dyn_.derivative<double>(t.x[k], t.u[k])).cwiseAbs().maxCoeff(), 1e-12);
  }

  // Bounds: x_0 = x_i exactly, x_N in the final box, h, actuators and inputs within limits
  // (soft bounds hold to the defect tolerance in their scaled units).
  EXPECT_EQ(t.x.front(), p.x_initial);
  const double slack = options_.defect_tolerance;
  for (int i = 0; i < core::kStateDim; ++i) {
    EXPECT_LE(std::abs(t.x.back()[i] - p.x_final[i]), options_.final_box[i] + slack * options_.defect_scale[i])
        << "final state component " << i;
  }
  EXPECT_GE(t.h_s, options_.h_min_s);
  EXPECT_LE(t.h_s, options_.h_max_s);
  for (std::size_t k = 0; k < t.x.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(t.x[k][sx::kDefl + i]), airframe_.limits.deflection_max_rad[i] + slack * 0.1);
      EXPECT_LE(std::abs(t.u[k][su::kSurfaceRates + i]), airframe_.limits.surface_rate_max_rad_s[i] + slack);
    }
    EXPECT_GE(t.u[k][su::kThrottle], airframe_.limits.throttle_min - slack * 0.1);
    EXPECT_LE(t.u[k][su::kThrottle], airframe_.limits.throttle_max + slack * 0.1);
    EXPECT_LT(std::abs(t.x[k][sx::kEuler + 1]), kPi / 2 - options_.pitch_margin_rad + slack * 0.1);
  }

  // Open loop: the inputs integrated with RK4 end near x_N.
  const core::StateVector x_end = integrate(dyn_, t);
  const double pos_err = (x_end.head<3>() - t.x.back().head<3>()).norm();
  const double att_err = (x_end.segment<3>(sx::kEuler) - t.x.back().segment<3>(sx::kEuler)).norm();
  const double vel_err = (x_end.segment<3>(sx::kVel) - t.x.back().segment<3>(sx::kVel)).norm();
  std::printf("straight: %d rounds, %d iterations, h %.4f s, max defect %.2e; RK4 open loop ends %.2e m, %.2e rad, "
              "%.2e m/s from x_N\n",
              r.stats.al_rounds, r.stats.iterations, t.h_s, defect, pos_err, att_err, vel_err);
  EXPECT_LT(pos_err, 0.02);
  EXPECT_LT(att_err, 0.01);
  EXPECT_LT(vel_err, 0.05);
}

TEST_F(TranscriptionTest, NinetyDegreeTurnIsFeasibleAndReproducible) {
  DirectTranscription dt(dyn_, options_);
  TranscriptionProblem p = problem({8.5, 13.0, 1.5}, kPi / 2, *open_);
  p.x_final = trim5_.stateAt({8.5, 13.0, 1.5}, kPi / 2);
  const TranscriptionResult a = dt.solve(p);
  ASSERT_TRUE(a.feasible) << a.stats.message;
  EXPECT_LE(maxScaledDefect(dyn_, a.trajectory, options_.defect_scale), options_.defect_tolerance);
  EXPECT_NEAR(a.trajectory.x.back()[sx::kEuler + 2], kPi / 2, options_.final_box[sx::kEuler + 2] + 1e-3);
  // Same inputs, same instance or a new one: bit-identical (iteration caps only).
  const TranscriptionResult b = dt.solve(p);
  DirectTranscription other(dyn_, options_);
  const TranscriptionResult c = other.solve(p);
  for (const TranscriptionResult* r : {&b, &c}) {
    EXPECT_EQ(r->stats.iterations, a.stats.iterations);
    EXPECT_EQ(r->trajectory.h_s, a.trajectory.h_s);
    for (std::size_t k = 0; k < a.trajectory.x.size(); ++k) {
      EXPECT_EQ(r->trajectory.x[k], a.trajectory.x[k]);
      EXPECT_EQ(r->trajectory.u[k], a.trajectory.u[k]);
    }
  }
}

/// The mission goal is a position: TranscriptionProblem::at_goal swaps in goal_box (any yaw).
/// 2.5 m ahead and 0.6 m to the side, the thesis box (yaw ±0.1 rad about the path's heading)
/// asks for an S-turn that 4 × 32 iterations do not find; the goal box asks only to get there.
/// (Not every such pair differs: some goals are feasible with both boxes, and at 4 × 15
/// iterations this one is infeasible with both.)
TEST_F(TranscriptionTest, GoalBoxReachesAGoalOffTheLineThatTheHeadingBoxCannot) {
  TranscriptionOptions o = options_;
  o.max_iterations = 32;  // the observed-map budget
  DirectTranscription dt(dyn_, o);
  const Eigen::Vector3d goal(7.5, 10.6, 1.5);
  TranscriptionProblem p = problem(goal, 0.0, *open_);
  const TranscriptionResult held = dt.solve(p);
  std::printf("heading box: feasible %d, %s\n", held.feasible, held.stats.message.c_str());
  EXPECT_FALSE(held.feasible);
  p.at_goal = true;
  const TranscriptionResult r = dt.solve(p);
  ASSERT_TRUE(r.feasible) << r.stats.message;
  EXPECT_LE(maxScaledDefect(dyn_, r.trajectory, options_.defect_scale), options_.defect_tolerance);
  const core::StateVector& xN = r.trajectory.x.back();
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(xN[i] - goal[i]), options_.goal_box[i] + 1e-3) << i;
  EXPECT_LE(std::abs(xN[sx::kEuler]), options_.goal_box[sx::kEuler] + 1e-3);
  EXPECT_GT(std::abs(xN[sx::kEuler + 2]), options_.final_box[sx::kEuler + 2]);  // the freedom it used
  std::printf("goal box: yaw at the goal %.3f rad, %d iterations\n", xN[sx::kEuler + 2], r.stats.iterations);
}

TEST_F(TranscriptionTest, FinalBoxInsideAWallIsReportedInfeasible) {
  const auto walls = wallMap();
  DirectTranscription dt(dyn_, options_);
  const TranscriptionResult r = dt.solve(problem({11, 10, 1.5}, 0.0, *walls));  // box centred in the wall
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.trajectory.feasible);
  EXPECT_GT(r.stats.max_violation_m, options_.obstacle_tolerance_m);
  EXPECT_FALSE(r.stats.message.empty());
  EXPECT_EQ(r.stats.al_rounds, options_.al_rounds);  // every round tried
}

TEST_F(TranscriptionTest, FinalBoxOutOfReachIsReportedInfeasible) {
  DirectTranscription dt(dyn_, options_);
  // 30 m ahead: more than N h_max = 2 s at the 12 m/s speed bound.
  const TranscriptionResult r = dt.solve(problem({35, 10, 1.5}, 0.0, *open_));
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.trajectory.feasible);
  EXPECT_FALSE(r.stats.message.empty());
  EXPECT_GT(std::max(r.stats.max_defect, r.stats.max_bound), options_.defect_tolerance);
}

TEST_F(TranscriptionTest, FinalBoxOutsideTheStateBoundsFailsAtOnce) {
  DirectTranscription dt(dyn_, options_);
  TranscriptionProblem p = problem({11, 10, 1.5}, 0.0, *open_);
  p.x_final[sx::kEuler + 1] = 3.0;  // pitch box [2, 4] vs |pitch| ≤ π/2 − margin
  const TranscriptionResult r = dt.solve(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.stats.iterations, 0);
  EXPECT_NE(r.stats.message.find("final box"), std::string::npos) << r.stats.message;
}

TEST_F(TranscriptionTest, WarmStartsShiftThePreviousSolutionAndAreNoSlowerThanColdStarts) {
  // Receding horizon around a left turn: each cycle starts two knots into the previous
  // solution and the final box moves 1 m further along a circle of radius 4 m. The cold seed
  // here is already close (straight interpolation to a box 1 s ahead), so the gain is small;
  // the closed-loop test in nmpc_planner_test.cpp measures it where it matters.
  DirectTranscription dt(dyn_, options_);
  const Eigen::Vector2d centre(5.0, 14.0);
  const auto onCircle = [&](double s_m) {  // arc length from (5, 10) heading +x
    const double a = s_m / 4.0;
    return std::pair{Eigen::Vector3d(centre.x() + 4.0 * std::sin(a), centre.y() - 4.0 * std::cos(a), 1.5), a};
  };
  auto [p0, yaw0] = onCircle(5.0);
  TranscriptionProblem p = problem(p0, yaw0, *open_);
  p.x_final = trim5_.stateAt(p0, yaw0);
  TranscriptionResult prev = dt.solve(p);
  ASSERT_TRUE(prev.feasible) << prev.stats.message;
  int warm_total = 0, cold_total = 0;
  for (int cycle = 1; cycle <= 4; ++cycle) {
    TranscriptionProblem next = p;
    next.t_start_ns = prev.trajectory.t_start_ns + core::secondsToNs(2 * prev.trajectory.h_s);
    next.x_initial = prev.trajectory.x[2];
    auto [pf, yawf] = onCircle(5.0 + 1.0 * cycle);
    next.x_final = trim5_.stateAt(pf, yawf);
    const TranscriptionResult warm = dt.solve(next, &prev.trajectory);
    const TranscriptionResult cold = dt.solve(next);
    ASSERT_TRUE(warm.feasible) << "cycle " << cycle << ": " << warm.stats.message;
    EXPECT_TRUE(warm.stats.warm_started);
    EXPECT_FALSE(cold.stats.warm_started);
    std::printf("cycle %d: warm %d iterations (%.2f ms), cold %d iterations (%.2f ms, %s)\n", cycle,
                warm.stats.iterations, warm.stats.solve_ms, cold.stats.iterations, cold.stats.solve_ms,
                cold.feasible ? "feasible" : "infeasible");
    warm_total += warm.stats.iterations;
    cold_total += cold.stats.iterations;
    prev = warm;
  }
  EXPECT_LE(warm_total, cold_total);
}

TEST_F(TranscriptionTest, WallClockCapOnTheClockPassedEndsTheSolveAndIsReported) {
  TranscriptionOptions o = options_;
  o.max_solve_ms = 5.0;
  DirectTranscription dt(dyn_, o);
  const SteppingClock clock(10 * core::kNsPerMs);  // the cap has passed at the first look
  const TranscriptionResult r = dt.solve(problem({35, 10, 1.5}, 0.0, *open_), nullptr, &clock);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.stats.hit_time_cap);
  EXPECT_EQ(r.stats.al_rounds, 0);
  EXPECT_GT(r.stats.solve_ms, 5.0);
}

/// TranscriptionProblem::max_solve_ms (the planner's cycle budget) caps a solve like the
/// option, and of the two the smaller applies (solveCapMs).
TEST_F(TranscriptionTest, TheProblemsOwnCapEndsTheSolveAndTheSmallerCapApplies) {
  TranscriptionOptions o = options_;
  o.max_solve_ms = 0.0;
  DirectTranscription dt(dyn_, o);
  TranscriptionProblem p = problem({35, 10, 1.5}, 0.0, *open_);
  p.max_solve_ms = 5.0;
  const SteppingClock clock(10 * core::kNsPerMs);  // the cap has passed at the first look
  const TranscriptionResult r = dt.solve(p, nullptr, &clock);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.stats.hit_time_cap);
  EXPECT_EQ(r.stats.al_rounds, 0);

  TranscriptionOptions both = options_;
  EXPECT_DOUBLE_EQ(solveCapMs(both, TranscriptionProblem{}), 0.0);
  both.max_solve_ms = 30.0;
  EXPECT_DOUBLE_EQ(solveCapMs(both, TranscriptionProblem{}), 30.0);
  EXPECT_DOUBLE_EQ(solveCapMs(both, p), 5.0);
  p.max_solve_ms = 50.0;
  EXPECT_DOUBLE_EQ(solveCapMs(both, p), 30.0);
  both.max_solve_ms = 0.0;
  EXPECT_DOUBLE_EQ(solveCapMs(both, p), 50.0);
}

TEST_F(TranscriptionTest, WithoutAClockTheWallClockCapDoesNothing) {
  TranscriptionOptions capped = options_;
  capped.max_solve_ms = 1e-6;  // would expire before the first round on any clock
  TranscriptionOptions uncapped = options_;
  uncapped.max_solve_ms = 0.0;
  DirectTranscription a(dyn_, capped);
  DirectTranscription b(dyn_, uncapped);
  TranscriptionProblem p = problem({11, 10, 1.5}, 0.0, *open_);
  p.guide_duration_s = 1.3;  // a wrong duration: the solver has to work (see above)
  const TranscriptionResult ra = a.solve(p);
  const TranscriptionResult rb = b.solve(p);
  EXPECT_TRUE(ra.feasible) << ra.stats.message;
  EXPECT_FALSE(ra.stats.hit_time_cap);
  EXPECT_GT(ra.stats.iterations, 0);
  EXPECT_EQ(ra.stats.iterations, rb.stats.iterations);
  ASSERT_EQ(ra.trajectory.x.size(), rb.trajectory.x.size());
  for (std::size_t k = 0; k < ra.trajectory.x.size(); ++k) {
    EXPECT_EQ(ra.trajectory.x[k], rb.trajectory.x[k]);
    EXPECT_EQ(ra.trajectory.u[k], rb.trajectory.u[k]);
  }
  EXPECT_EQ(ra.stats.solve_ms, 0.0);  // no clock read
}

/// The ConfigError TranscriptionOptions::fromConfig raises for `yaml` (file "mission.yaml"),
/// or "no error".
std::string optionsError(const std::string& yaml) {
  try {
    const core::ConfigNode n = core::ConfigNode::parse(yaml, "mission.yaml");
    (void)TranscriptionOptions::fromConfig(n.child("planner"));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TranscriptionOptions, TheAdaptiveRoundBudgetIsOffByDefaultAndValidatedNamingTheKey) {
  const TranscriptionOptions d;
  EXPECT_EQ(d.hopeless_infeasibility, 0.0);
  EXPECT_EQ(d.near_feasible_rounds, 0);
  const core::ConfigNode ok = core::ConfigNode::parse(
      "planner: {hopeless_infeasibility: 0.3, hopeless_after_rounds: 3, near_feasible_rounds: 2, "
      "near_feasible_infeasibility: 0.02}",
      "mission.yaml");
  const TranscriptionOptions o = TranscriptionOptions::fromConfig(ok.child("planner"));
  EXPECT_EQ(o.hopeless_infeasibility, 0.3);
  EXPECT_EQ(o.hopeless_after_rounds, 3);
  EXPECT_EQ(o.near_feasible_rounds, 2);
  EXPECT_EQ(o.near_feasible_infeasibility, 0.02);
  EXPECT_NE(o.describe().find("ended after 3 when infeasibility > 0.3"), std::string::npos) << o.describe();
  EXPECT_NE(o.describe().find("up to 2 more when <= 0.02"), std::string::npos) << o.describe();
  for (const std::string key : {"hopeless_infeasibility: -1", "hopeless_after_rounds: 0", "near_feasible_rounds: -1",
                                "near_feasible_infeasibility: -0.1"}) {
    const std::string error = optionsError("planner: {" + key + "}");
    EXPECT_NE(error.find("planner." + key.substr(0, key.find(':'))), std::string::npos) << key << ": " << error;
  }
}

TEST(TranscriptionOptions, ReadsItsKeysAndRejectsBadValues) {
  const core::ConfigNode ok = core::ConfigNode::parse(
      "planner: {knots: 12, h_min_s: 0.01, h_max_s: 0.15, obstacle_radius_m: 0.5, max_iterations: 20, "
      "al_rounds: 3, max_solve_ms: 40, warm_start: false, ceiling_m: 2.5, rate_hz: 5}",
      "mission.yaml");
  const TranscriptionOptions o = TranscriptionOptions::fromConfig(ok.child("planner"));
  EXPECT_EQ(o.knots, 12);
  EXPECT_EQ(o.h_max_s, 0.15);
  EXPECT_EQ(o.obstacle_radius_m, 0.5);
  EXPECT_EQ(o.max_iterations, 20);
  EXPECT_EQ(o.al_rounds, 3);
  EXPECT_EQ(o.max_solve_ms, 40.0);
  EXPECT_FALSE(o.warm_start);
  EXPECT_EQ(o.ceiling_m, 2.5);
  EXPECT_EQ(o.final_box, thesisFinalBox());
  EXPECT_EQ(o.goal_box, goalFinalBox());
  EXPECT_EQ(o.goal_box[5], 3.1416);  // any yaw at the goal
  EXPECT_EQ(o.goal_box[0], o.final_box[0]);
  EXPECT_NE(o.describe().find("N 12"), std::string::npos);

  const auto bad = [](const std::string& yaml) {
    const core::ConfigNode n = core::ConfigNode::parse(yaml, "mission.yaml");
    EXPECT_THROW((void)TranscriptionOptions::fromConfig(n.child("planner")), core::ConfigError) << yaml;
  };
  bad("planner: {knots: 1}");
  bad("planner: {h_min_s: 0.3, h_max_s: 0.2}");
  bad("planner: {final_box: [1, 2, 3]}");
  bad("planner: {goal_final_box: [1, 2, 3]}");
  bad("planner: {initial_box: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1]}");
  bad("planner: {floor_m: 2, ceiling_m: 1}");
  bad("planner: {warm_start: maybe}");
  const std::string error = optionsError("planner: {al_rounds: 0}");
  EXPECT_NE(error.find("planner.al_rounds"), std::string::npos) << error;
  EXPECT_NE(error.find("mission.yaml"), std::string::npos) << error;
}

}  // namespace
}  // namespace aerobat::planning
