// The Ipopt transcription backend (planner.solver: ipopt) on problems recorded from a flight
// (tests/data/problems, `aerobat run --record-problems`): feasible, and every constraint of
// eq. 4.1–4.2 holds when checked independently of the solver; deterministic; the visibility
// cost (eq. 5.2) raises Σσ without breaking a constraint; the wall-clock cap acts only on the
// clock passed. The Ceres backend's own tests are transcription_test.cpp and
// tests/integration/recorded_problems_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/problem_log.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/planning/direct_transcription.hpp"
#include "aerobat/planning/transcription_solver.hpp"
#include "aerobat/planning/visibility_cost.hpp"
#include "stepping_clock.hpp"
#include "transcription_checks.hpp"

namespace aerobat::planning {
namespace {

namespace sx = core::sx;
namespace su = core::su;

std::filesystem::path sourceDir() {
  const char* d = std::getenv("AEROBAT_SOURCE_DIR");
  return d ? std::filesystem::path(d) : std::filesystem::current_path();
}

/// The hallway UKF flight's problems with its mission (options, airframe), read once.
struct Hallway {
  apps::ProblemLog log = apps::readProblemLog(sourceDir() / "tests/data/problems/hallway_ukf_s1.jsonl");
  apps::Mission mission = apps::loadMission(sourceDir() / log.mission, log.sets, log.seed);
  model::FixedWingDynamics dyn{mission.airframe};

  /// The feasible problem the flight's (Ceres) solve spent most iterations on.
  [[nodiscard]] const apps::RecordedProblem& hardest() const {
    return *std::max_element(log.problems.begin(), log.problems.end(), [](const auto& a, const auto& b) {
      return (a.feasible ? a.iterations : -1) < (b.feasible ? b.iterations : -1);
    });
  }
  [[nodiscard]] TranscriptionOptions options(bool cost = false) const {
    TranscriptionOptions o = mission.nmpc.transcription;
    o.solver = TranscriptionBackend::kIpopt;
    o.visibility.enabled = cost;
    return o;
  }
};

const Hallway& hallway() {
  static const Hallway h;
  return h;
}

/// Every constraint of the result checked from its knots alone: defects from the dynamics,
/// clearance from the field, floor and ceiling, x_0 = x_i exactly, x_N in the final box, h,
/// state and input bounds (soft bounds to the defect tolerance in their scaled units).
void expectConstraintsHold(const model::FixedWingDynamics& dyn, const TranscriptionOptions& o, double radius,
                           const apps::RecordedProblem& p, const mapping::DistanceField2D& field,
                           const core::Trajectory& t) {
  const double tol = o.defect_tolerance;
  EXPECT_LE(test::maxScaledDefect(dyn, o, t), tol * (1 + 1e-6) + 1e-9) << "problem " << p.seq;
  EXPECT_GE(test::minWallMargin(dyn, field, radius, t), -o.obstacle_tolerance_m - 1e-9) << "problem " << p.seq;
  EXPECT_GE(test::minFloorCeilingMargin(dyn, o, radius, t), -o.obstacle_tolerance_m - 1e-9) << "problem " << p.seq;
  EXPECT_EQ(t.x.front(), p.problem.x_initial) << "problem " << p.seq;
  const StateBox& box = p.problem.at_goal ? o.goal_box : o.final_box;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(t.x.back()[i] - p.problem.x_final[i]), box[i] + tol * o.defect_scale[i])
        << "problem " << p.seq << " final position " << i;
  }
  EXPECT_GE(t.h_s, o.h_min_s);
  EXPECT_LE(t.h_s, o.h_max_s);
  const model::AirframeLimits& lim = dyn.params().limits;
  for (std::size_t k = 0; k < t.x.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(t.x[k][sx::kDefl + i]), lim.deflection_max_rad[i] + tol * o.defect_scale[sx::kDefl + i]);
      EXPECT_LE(std::abs(t.u[k][su::kSurfaceRates + i]), lim.surface_rate_max_rad_s[i] + tol);
    }
    EXPECT_GE(t.u[k][su::kThrottle], lim.throttle_min - tol * 0.1);
    EXPECT_LE(t.u[k][su::kThrottle], lim.throttle_max + tol * 0.1);
    EXPECT_LT(std::abs(t.x[k][sx::kEuler + 1]), std::numbers::pi / 2 - o.pitch_margin_rad + tol * 0.1);
  }
}

TEST(IpoptTranscription, TheSolverKeyPicksTheBackend) {
  const core::ConfigNode yaml = core::ConfigNode::parse("planner: {solver: ipopt}", "mission.yaml");
  const TranscriptionOptions o = TranscriptionOptions::fromConfig(yaml.child("planner"));
  EXPECT_EQ(o.solver, TranscriptionBackend::kIpopt);
  EXPECT_EQ(TranscriptionOptions().solver, TranscriptionBackend::kCeres);  // the default
  EXPECT_NE(o.describe().find("solver: Ipopt"), std::string::npos) << o.describe();
  EXPECT_NE(TranscriptionOptions().describe().find("solver: Ceres LM"), std::string::npos);
  try {
    const core::ConfigNode bad = core::ConfigNode::parse("planner: {solver: snopt}", "mission.yaml");
    (void)TranscriptionOptions::fromConfig(bad.child("planner"));
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mission.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("planner.solver"), std::string::npos) << what;
    EXPECT_NE(what.find("ceres, ipopt"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  const model::FixedWingDynamics& dyn = hallway().dyn;
  const auto ceres = makeTranscriptionSolver(dyn, TranscriptionOptions());
  const auto ipopt = makeTranscriptionSolver(dyn, o);
  EXPECT_NE(dynamic_cast<DirectTranscription*>(ceres.get()), nullptr);
  EXPECT_EQ(dynamic_cast<DirectTranscription*>(ipopt.get()), nullptr);
  EXPECT_EQ(ipopt->options().solver, TranscriptionBackend::kIpopt);
}

TEST(IpoptTranscription, ARecordedProblemIsFeasibleAndItsConstraintsHoldCheckedIndependently) {
  const Hallway& h = hallway();
  const apps::RecordedProblem& p = h.hardest();
  ASSERT_FALSE(p.warm_start.empty());
  const TranscriptionOptions o = h.options();
  const auto solver = makeTranscriptionSolver(h.dyn, o);
  const mapping::DistanceField2D field = p.field();
  TranscriptionProblem prob = p.problem;
  prob.field = &field;
  for (const bool warm : {false, true}) {
    const TranscriptionResult r = solver->solve(prob, warm ? &p.warm_start : nullptr);
    std::printf("problem %llu (%s): flight's Ceres solve %d iterations; Ipopt %s in %d iterations, %d run(s)\n",
                static_cast<unsigned long long>(p.seq), warm ? "warm" : "cold", p.iterations,
                r.feasible ? "feasible" : "infeasible", r.stats.iterations, r.stats.al_rounds);
    ASSERT_TRUE(r.feasible) << r.stats.message;
    EXPECT_TRUE(r.trajectory.feasible);
    EXPECT_EQ(r.stats.warm_started, warm);
    EXPECT_EQ(r.stats.al_rounds, 1);
    EXPECT_GT(r.stats.iterations, 0);
    EXPECT_LE(r.stats.iterations, o.al_rounds * o.max_iterations);
    EXPECT_TRUE(r.stats.message.empty());
    EXPECT_EQ(r.trajectory.t_start_ns, p.problem.t_start_ns);
    ASSERT_EQ(r.trajectory.intervals(), o.knots);
    // The solver's own figures agree with the independent check.
    EXPECT_NEAR(test::maxScaledDefect(h.dyn, o, r.trajectory), r.stats.max_defect, 1e-9);
    for (std::size_t k = 0; k < r.trajectory.x.size(); ++k) {
      EXPECT_LT((r.trajectory.xdot[k] - h.dyn.derivative(r.trajectory.x[k], r.trajectory.u[k])).cwiseAbs().maxCoeff(),
                1e-12);
    }
    expectConstraintsHold(h.dyn, o, solver->obstacleRadius(), p, field, r.trajectory);
  }
}

TEST(IpoptTranscription, EveryFeasibleResultOfAFlightHoldsItsConstraints) {
  const Hallway& h = hallway();
  const TranscriptionOptions o = h.options();
  const auto solver = makeTranscriptionSolver(h.dyn, o);
  int feasible = 0;
  for (std::size_t i = 0; i < h.log.problems.size(); ++i) {
    const apps::RecordedProblem& p = h.log.problems[i];
    const mapping::DistanceField2D field = p.field();
    TranscriptionProblem prob = p.problem;
    prob.field = &field;
    const core::Trajectory* warm = p.warm_start.empty() ? nullptr : &p.warm_start;
    const TranscriptionResult r = solver->solve(prob, warm);
    if (i % 10 == 0) {  // a replay is the flight's solve: a fresh instance gives the same result
      const TranscriptionResult fresh = makeTranscriptionSolver(h.dyn, o)->solve(prob, warm);
      EXPECT_EQ(fresh.stats.iterations, r.stats.iterations) << "problem " << p.seq;
      EXPECT_EQ(fresh.trajectory.x, r.trajectory.x) << "problem " << p.seq;
    }
    if (!r.feasible) continue;
    ++feasible;
    expectConstraintsHold(h.dyn, o, solver->obstacleRadius(), p, field, r.trajectory);
  }
  std::printf("Ipopt: %d of %zu recorded problems feasible\n", feasible, h.log.problems.size());
  EXPECT_GT(feasible, static_cast<int>(h.log.problems.size()) / 2);
}

TEST(IpoptTranscription, SameInputsGiveBitIdenticalResults) {
  const Hallway& h = hallway();
  const apps::RecordedProblem& p = h.hardest();
  const mapping::DistanceField2D field = p.field();
  TranscriptionProblem prob = p.problem;
  prob.field = &field;
  const auto a = makeTranscriptionSolver(h.dyn, h.options());
  const TranscriptionResult first = a->solve(prob);
  ASSERT_TRUE(first.feasible) << first.stats.message;
  // Other solves in between must not matter (the backend keeps Ipopt's and MUMPS' structures
  // from solve to solve): the same problem warm, and another problem.
  (void)a->solve(prob, &p.warm_start);
  const apps::RecordedProblem& q = h.log.problems.front();
  const mapping::DistanceField2D q_field = q.field();
  TranscriptionProblem other_prob = q.problem;
  other_prob.field = &q_field;
  (void)a->solve(other_prob);
  const TranscriptionResult again = a->solve(prob);
  const TranscriptionResult other = makeTranscriptionSolver(h.dyn, h.options())->solve(prob);
  for (const TranscriptionResult* r : {&again, &other}) {
    EXPECT_EQ(r->stats.iterations, first.stats.iterations);
    EXPECT_EQ(r->trajectory.h_s, first.trajectory.h_s);
    for (std::size_t k = 0; k < first.trajectory.x.size(); ++k) {
      EXPECT_EQ(r->trajectory.x[k], first.trajectory.x[k]);
      EXPECT_EQ(r->trajectory.u[k], first.trajectory.u[k]);
    }
  }
}

TEST(IpoptTranscription, TheCostRaisesVisibilityAndKeepsEveryConstraint) {
  const Hallway& h = hallway();
  const TranscriptionOptions o = h.options(true);
  const auto solver = makeTranscriptionSolver(h.dyn, o);
  int raised = 0, solved = 0;
  for (std::size_t i = 0; i < h.log.problems.size(); i += 5) {  // every fifth problem
    const apps::RecordedProblem& p = h.log.problems[i];
    const mapping::DistanceField2D field = p.field();
    TranscriptionProblem prob = p.problem;
    prob.field = &field;
    const TranscriptionResult r = solver->solve(prob, p.warm_start.empty() ? nullptr : &p.warm_start);
    if (!r.feasible || r.stats.features == 0) continue;
    ++solved;
    expectConstraintsHold(h.dyn, o, solver->obstacleRadius(), p, field, r.trajectory);
    // Never less visible than the first feasible iterate; Σσ recomputed from the knots.
    EXPECT_GE(r.stats.visibility, r.stats.visibility_first_feasible);
    const VisibilityCost vis(p.problem.features_W, o.visibility);
    double s = 0.0;
    for (std::size_t k = 1; k < r.trajectory.x.size(); ++k) s += vis.visibilitySum(r.trajectory.x[k]);
    EXPECT_NEAR(s, r.stats.visibility, 1e-9 * std::max(1.0, s));
    EXPECT_GT(r.stats.visibility_iterations, 0);
    EXPECT_LE(r.stats.visibility_iterations, o.visibility.max_iterations);
    raised += r.stats.visibility > r.stats.visibility_first_feasible + 1e-9 ? 1 : 0;
  }
  std::printf("the cost raised visibility in %d of %d problems\n", raised, solved);
  ASSERT_GT(solved, 5);
  EXPECT_GT(raised, solved / 2);
}

TEST(IpoptTranscription, TheWallClockCapActsOnlyOnTheClockPassed) {
  const Hallway& h = hallway();
  const apps::RecordedProblem& p = h.hardest();
  const mapping::DistanceField2D field = p.field();
  TranscriptionProblem prob = p.problem;
  prob.field = &field;
  prob.x_final[sx::kPos] += 30.0;  // far out of reach: the solver runs to its caps
  prob.guide_p_W.clear();
  TranscriptionOptions o = h.options();
  o.max_solve_ms = 5.0;
  const auto solver = makeTranscriptionSolver(h.dyn, o);
  // The cap has passed at the first look: no run.
  const SteppingClock late(10 * core::kNsPerMs);
  const TranscriptionResult none = solver->solve(prob, nullptr, &late);
  EXPECT_FALSE(none.feasible);
  EXPECT_TRUE(none.stats.hit_time_cap);
  EXPECT_EQ(none.stats.al_rounds, 0);
  // 1 ms per clock reading: the run ends after a few iterations.
  const SteppingClock steps(core::kNsPerMs);
  const TranscriptionResult cut = solver->solve(prob, nullptr, &steps);
  EXPECT_FALSE(cut.feasible);
  EXPECT_TRUE(cut.stats.hit_time_cap);
  EXPECT_EQ(cut.stats.al_rounds, 1);
  EXPECT_LT(cut.stats.iterations, 10);
  EXPECT_NE(cut.stats.message.find("time cap hit"), std::string::npos) << cut.stats.message;
  // Without a clock the cap does nothing: the iteration cap ends the solve.
  const TranscriptionResult uncapped = solver->solve(prob);
  EXPECT_FALSE(uncapped.feasible);
  EXPECT_FALSE(uncapped.stats.hit_time_cap);
  EXPECT_GT(uncapped.stats.iterations, cut.stats.iterations);
  EXPECT_EQ(uncapped.stats.solve_ms, 0.0);
  std::printf("out of reach: %s\n", uncapped.stats.message.c_str());
  // The problem's own cap (the planner's cycle budget) caps it as well: the smaller applies.
  o.max_solve_ms = 0.0;
  const auto budgeted = makeTranscriptionSolver(h.dyn, o);
  prob.max_solve_ms = 5.0;
  const SteppingClock late_again(10 * core::kNsPerMs);
  const TranscriptionResult none_again = budgeted->solve(prob, nullptr, &late_again);
  EXPECT_TRUE(none_again.stats.hit_time_cap);
  EXPECT_EQ(none_again.stats.al_rounds, 0);
}

}  // namespace
}  // namespace aerobat::planning
