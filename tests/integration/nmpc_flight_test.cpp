// Closed-loop flights of the whole stack (thesis ch. 4): known map, true state, lockstep and
// real time.
#include <filesystem>

#include <gtest/gtest.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;

TEST(NmpcFlight, KnownMapHallwayReachesTheGoal) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {}, 1);
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_TRUE(s.success);
  EXPECT_LE(s.goal_distance_m, m.goal.tolerance_m);
  EXPECT_GT(s.min_clearance_m, m.airframe.collision_radius_m);
  // Replanning at 5 Hz over the flight, nearly all of it feasible.
  EXPECT_GE(s.solves, static_cast<long long>(4.0 * s.flight_time_s));
  EXPECT_GE(s.feasible, s.solves * 8 / 10);
  for (const auto& t : s.tasks) EXPECT_EQ(t.deadline_misses, 0u) << t.name;
}

TEST(NmpcFlight, KnownMapHallwayReachesTheGoalInRealTime) {
  // Real time publishes each plan milliseconds after its release (lockstep: at release +
  // deadline), so policies queue up in control before they start: this flight is what caught a
  // hand-over that let the active policy run out. Deadline misses are not asserted (a shared
  // machine stalls); the flight must still succeed on nearly all-feasible plans.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "real-time flight: sanitizer builds run the planner 5-15x slower than its deadline";
#endif
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {}, 2);
  RunArgs args;
  args.clock = core::ClockKind::kRealtime;
  args.quiet = true;
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_GE(s.solves, static_cast<long long>(4.0 * s.flight_time_s));
  EXPECT_GE(s.feasible, s.solves * 8 / 10);
  int no_policy = 0;
  for (const auto& e : log.events) no_policy += e.kind == core::EventKind::kNoPolicy;
  EXPECT_EQ(no_policy, 0);
}

}  // namespace
}  // namespace aerobat::apps
