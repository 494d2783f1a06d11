// Recorded planning problems (`aerobat run --record-problems`) replayed through the direct
// transcription with and without the visibility cost (thesis eq. 5.2): the problem log reads
// back what the planner posed, every plan marked feasible meets the tolerances when checked
// independently of the solver (Hermite–Simpson defects from the dynamics, clearance from the
// field), the cost raises Σσ, and it costs no feasible solves.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/problem_log.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/planning/direct_transcription.hpp"
#include "aerobat/planning/visibility_cost.hpp"
#include "../planning/transcription_checks.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

std::filesystem::path logPath(const char* name) { return test::sourceDir() / "tests/data/problems" / name; }

using planning::test::maxScaledDefect;
using planning::test::minWallMargin;

struct Replay {
  int solved = 0, feasible = 0;
  double visibility = 0.0;  ///< summed over the problems feasible in both arms
  std::vector<double> per_problem;  ///< Σσ of each problem's result (NaN when infeasible)
};

Replay replay(const ProblemLog& log, const Mission& mission, bool cost_on, bool warm) {
  planning::TranscriptionOptions o = mission.nmpc.transcription;
  o.visibility.enabled = cost_on;
  const model::FixedWingDynamics dyn(mission.airframe);
  planning::DirectTranscription tr(dyn, o);
  Replay r;
  for (const RecordedProblem& p : log.problems) {
    const mapping::DistanceField2D field = p.field();
    planning::TranscriptionProblem prob = p.problem;
    prob.field = &field;
    const bool use_warm = warm && !p.warm_start.empty();
    const planning::TranscriptionResult res = tr.solve(prob, use_warm ? &p.warm_start : nullptr);
    ++r.solved;
    if (!res.feasible) {
      r.per_problem.push_back(std::nan(""));
      continue;
    }
    ++r.feasible;
    // Every feasible plan meets the tolerances, checked independently of the solver.
    EXPECT_LE(maxScaledDefect(dyn, o, res.trajectory), o.defect_tolerance * (1 + 1e-6) + 1e-9)
        << "problem " << p.seq << (cost_on ? " with" : " without") << " the cost";
    EXPECT_GE(minWallMargin(dyn, field, tr.obstacleRadius(), res.trajectory), -o.obstacle_tolerance_m - 1e-9)
        << "problem " << p.seq;
    EXPECT_NEAR(res.trajectory.x.front()[0], p.problem.x_initial[0], 1e-12);
    // Σσ of the result, recomputed (not the solver's figure) over knots 1..N.
    const planning::VisibilityCost vis(p.problem.features_W, o.visibility);
    double s = 0.0;
    for (std::size_t k = 1; k < res.trajectory.x.size(); ++k) s += vis.visibilitySum(res.trajectory.x[k]);
    if (cost_on) {
      EXPECT_NEAR(s, res.stats.visibility, 1e-9 * std::max(1.0, s));
    }
    r.per_problem.push_back(s);
  }
  return r;
}

TEST(RecordedProblems, LogReadsBackWhatTheFlightPosed) {
  const ProblemLog log = readProblemLog(logPath("hallway_ukf_s1.jsonl"));
  EXPECT_EQ(log.mission, "config/missions/hallway.yaml");
  ASSERT_GE(log.problems.size(), 30u);
  int warm = 0, with_features = 0;
  for (const auto& p : log.problems) {
    ASSERT_TRUE(p.grid);
    EXPECT_GT(p.grid->width(), 0);
    warm += p.warm_start.empty() ? 0 : 1;
    with_features += p.problem.features_W.empty() ? 0 : 1;
    EXPECT_LE(p.problem.features_W.size(), 64u);
  }
  EXPECT_GT(warm, 0);
  EXPECT_GT(with_features, static_cast<int>(log.problems.size()) / 2);
}

// The log holds everything the solve depended on: replayed, every problem ends as it did in
// flight (the hallway's known map, and the default mission's observed stereo map with its
// known-space fields).
TEST(RecordedProblems, ReplayWithoutTheCostReproducesTheFlightsSolves) {
  for (const char* name : {"hallway_ukf_s1.jsonl", "default_s1_10s.jsonl"}) {
    const ProblemLog log = readProblemLog(logPath(name));
    const Mission mission = loadMission(test::sourceDir() / log.mission, log.sets, log.seed);
    const model::FixedWingDynamics dyn(mission.airframe);
    planning::DirectTranscription tr(dyn, mission.nmpc.transcription);
    ASSERT_GE(log.problems.size(), 30u) << name;
    for (const RecordedProblem& p : log.problems) {
      const mapping::DistanceField2D field = p.field();
      planning::TranscriptionProblem prob = p.problem;
      prob.field = &field;
      const auto res = tr.solve(prob, p.warm_start.empty() ? nullptr : &p.warm_start);
      EXPECT_EQ(res.feasible, p.feasible) << name << " problem " << p.seq;
      EXPECT_EQ(res.stats.iterations, p.iterations) << name << " problem " << p.seq;
    }
  }
}

// planner.near_feasible_rounds / hopeless_infeasibility on two problems of a camera-blackout
// flight (default mission, seed 16, camera_blackout:at=10:for=1): at 10.6 s the solve ended at
// its four rounds just short of feasible, at 11.0 s (the vehicle at the stale frontier) far
// from it. With the adaptive budget the first is finished in extra rounds and passes the
// independent checks; the second ends after two rounds, with fewer iterations.
TEST(RecordedProblems, TheAdaptiveRoundBudgetFinishesANearFeasibleSolveAndEndsAHopelessOne) {
  const ProblemLog log = readProblemLog(logPath("default_blackout_s16.jsonl"));
  const Mission mission = loadMission(test::sourceDir() / log.mission, log.sets, log.seed);
  ASSERT_EQ(log.problems.size(), 2u);
  const model::FixedWingDynamics dyn(mission.airframe);
  const planning::TranscriptionOptions base = mission.nmpc.transcription;
  planning::TranscriptionOptions adaptive = base;
  adaptive.near_feasible_rounds = 2;
  adaptive.hopeless_infeasibility = 0.3;
  planning::DirectTranscription fixed_budget(dyn, base);
  planning::DirectTranscription adaptive_budget(dyn, adaptive);
  std::vector<planning::TranscriptionResult> before, after;
  std::vector<mapping::DistanceField2D> fields;
  fields.reserve(log.problems.size());
  for (const RecordedProblem& p : log.problems) {
    fields.push_back(p.field());
    planning::TranscriptionProblem prob = p.problem;
    prob.field = &fields.back();
    before.push_back(fixed_budget.solve(prob, nullptr));
    after.push_back(adaptive_budget.solve(prob, nullptr));
    // Off, the flight's solve: infeasible after every round.
    EXPECT_FALSE(before.back().feasible) << p.seq;
    EXPECT_EQ(before.back().stats.iterations, p.iterations) << p.seq;
    EXPECT_EQ(before.back().stats.al_rounds, base.al_rounds) << p.seq;
    EXPECT_EQ(before.back().stats.extra_rounds, 0);
    EXPECT_FALSE(before.back().stats.ended_hopeless);
  }
  const planning::TranscriptionResult& near = after[0];
  EXPECT_TRUE(near.feasible) << near.stats.message;
  EXPECT_GE(near.stats.extra_rounds, 1);
  EXPECT_LE(near.stats.extra_rounds, adaptive.near_feasible_rounds);
  EXPECT_FALSE(near.stats.ended_hopeless);
  EXPECT_LE(maxScaledDefect(dyn, adaptive, near.trajectory), adaptive.defect_tolerance * (1 + 1e-6) + 1e-9);
  EXPECT_GE(minWallMargin(dyn, fields[0], adaptive_budget.obstacleRadius(), near.trajectory),
            -adaptive.obstacle_tolerance_m - 1e-9);
  const planning::TranscriptionResult& hopeless = after[1];
  EXPECT_FALSE(hopeless.feasible);
  EXPECT_TRUE(hopeless.stats.ended_hopeless);
  EXPECT_EQ(hopeless.stats.al_rounds, adaptive.hopeless_after_rounds);
  EXPECT_LT(hopeless.stats.iterations, before[1].stats.iterations);
  EXPECT_NE(hopeless.stats.message.find("ended as hopeless"), std::string::npos) << hopeless.stats.message;
}

TEST(RecordedProblems, AMalformedLogIsRefusedNamingFileAndLine) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "aerobat_bad_problems.jsonl";
  const auto errorOf = [&](const std::string& text) {
    std::ofstream(f) << text;
    try {
      (void)readProblemLog(f);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(errorOf("{\"format\": \"other\"}\n").find(":1: not an aerobat problem log"), std::string::npos);
  const std::string head = R"({"format":"aerobat-problems","version":1,"mission":"m.yaml","set":[],"seed":1})";
  EXPECT_NE(errorOf(head + "\nnot json\n").find(":2: not JSON"), std::string::npos);
  EXPECT_NE(errorOf(head + "\n" + R"({"grid":0,"width":2,"height":1,"resolution":0.1,"origin":[0,0],"cells":"3f"})")
                .find(":2: grid cells: bad run"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "\n" + R"({"problem":1})").find(":2: missing 't_plan_ns'"), std::string::npos);
  EXPECT_EQ(errorOf(head + "\n"), "");
  std::filesystem::remove(f);
}

TEST(RecordedProblems, TheCostRaisesVisibilityAndKeepsEveryConstraint) {
  const ProblemLog log = readProblemLog(logPath("hallway_ukf_s1.jsonl"));
  const Mission mission = loadMission(test::sourceDir() / log.mission, log.sets, log.seed);
  for (const bool warm : {false, true}) {
    const Replay off = replay(log, mission, false, warm);
    const Replay on = replay(log, mission, true, warm);
    ASSERT_EQ(off.per_problem.size(), on.per_problem.size());
    double sum_off = 0.0, sum_on = 0.0;
    int both = 0, higher = 0, lower = 0;
    for (std::size_t i = 0; i < on.per_problem.size(); ++i) {
      if (std::isnan(on.per_problem[i]) || std::isnan(off.per_problem[i])) continue;
      ++both;
      sum_off += off.per_problem[i];
      sum_on += on.per_problem[i];
      if (on.per_problem[i] > off.per_problem[i] + 1e-9) ++higher;
      if (on.per_problem[i] < off.per_problem[i] - 1e-9) ++lower;
    }
    std::printf("%s starts: feasible %d/%d without, %d/%d with; sum of visibility %.1f without, %.1f with; "
                "higher in %d, lower in %d of %d\n",
                warm ? "warm" : "cold", off.feasible, off.solved, on.feasible, on.solved, sum_off, sum_on, higher,
                lower, both);
    // Feasible share with the cost ≥ without − 1 point.
    EXPECT_GE(100.0 * on.feasible / on.solved, 100.0 * off.feasible / off.solved - 1.0);
    ASSERT_GT(both, 10);
    EXPECT_GT(sum_on, sum_off);
    EXPECT_GT(higher, both / 2);
  }
}

}  // namespace
}  // namespace aerobat::apps
