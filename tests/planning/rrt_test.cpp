#include "aerobat/planning/rrt_planner.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/planning/g2cbs_smoother.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"
#include "aerobat/planning/path_timed.hpp"
#include "stepping_clock.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;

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

RrtOptions testOptions() {
  RrtOptions o;  // the default time cap applies only with a clock: iteration cap only here
  o.max_iterations = 20000;
  return o;
}

const Eigen::Vector3d kStart(2.5, 2.5, 1.5);
const Eigen::Vector3d kGoal(14.5, 12.5, 1.8);

class RrtPlannerTest : public ::testing::Test {
 protected:
  std::shared_ptr<const mapping::MapSnapshot> map_ =
      mapping::MapSnapshot::build(lCorridor(), mapping::UnknownPolicy::kOccupied, 0, 1);
  const mapping::DistanceField2D& field() const { return map_->distanceField(); }
};

TEST_F(RrtPlannerTest, FindsPathAroundTheCornerWithClearance) {
  const RrtOptions opt = testOptions();
  RrtPlanner planner(opt, 42);
  const RrtResult res = planner.plan(kStart, kGoal, *map_);
  ASSERT_EQ(res.status, RrtStatus::kSolved) << rrtStatusName(res.status);
  ASSERT_GE(res.waypoints.size(), 3U);  // the corner needs at least one interior vertex
  EXPECT_TRUE(res.waypoints.front().isApprox(kStart));
  EXPECT_LT((res.waypoints.back() - kGoal).norm(), 1e-6);
  EXPECT_TRUE(res.stats.goal_valid);
  EXPECT_GT(res.stats.iterations, 0U);
  EXPECT_LE(res.stats.iterations, static_cast<std::uint64_t>(opt.max_iterations) + 1);
  EXPECT_GE(res.stats.raw_waypoints, res.waypoints.size());
  EXPECT_NEAR(res.stats.goal_distance_m, 0.0, 1e-6);

  for (const auto& w : res.waypoints) {
    EXPECT_TRUE(planner.isValid(w, field()));
    EXPECT_GE(field().distance(w.x(), w.y()), opt.radius_m);
  }
  // Every edge, sampled every 5 mm (10x finer than the planner's checks), keeps the radius.
  double min_clearance = 1e9;
  for (std::size_t i = 0; i + 1 < res.waypoints.size(); ++i) {
    const Eigen::Vector3d a = res.waypoints[i];
    const Eigen::Vector3d b = res.waypoints[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.005)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / n);
      min_clearance = std::min(min_clearance, field().distance(p.x(), p.y()));
      ASSERT_GE(p.z(), opt.z_min_m);
      ASSERT_LE(p.z(), opt.z_max_m);
    }
  }
  EXPECT_GE(min_clearance, opt.radius_m);
}

TEST_F(RrtPlannerTest, SameSeedGivesIdenticalPath) {
  RrtPlanner a(testOptions(), 7);
  RrtPlanner b(testOptions(), 7);
  for (int plan = 0; plan < 3; ++plan) {  // the whole sequence of plans repeats
    const RrtResult ra = a.plan(kStart, kGoal, *map_);
    const RrtResult rb = b.plan(kStart, kGoal, *map_);
    ASSERT_EQ(ra.status, RrtStatus::kSolved);
    ASSERT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.stats.iterations, rb.stats.iterations);
    ASSERT_EQ(ra.waypoints.size(), rb.waypoints.size());
    for (std::size_t i = 0; i < ra.waypoints.size(); ++i) {
      EXPECT_EQ(ra.waypoints[i], rb.waypoints[i]) << "plan " << plan << " waypoint " << i;  // bit-identical
    }
  }
}

TEST_F(RrtPlannerTest, DifferentSeedsExploreDifferently) {
  RrtPlanner a(testOptions(), 1);
  RrtPlanner b(testOptions(), 2);
  const RrtResult ra = a.plan(kStart, kGoal, *map_);
  const RrtResult rb = b.plan(kStart, kGoal, *map_);
  ASSERT_EQ(ra.status, RrtStatus::kSolved);
  ASSERT_EQ(rb.status, RrtStatus::kSolved);
  EXPECT_NE(ra.stats.iterations == rb.stats.iterations && ra.waypoints == rb.waypoints, true);
}

TEST_F(RrtPlannerTest, GoalInsideWallIsNeverSolved) {
  RrtOptions opt = testOptions();
  opt.max_iterations = 3000;
  RrtPlanner planner(opt, 3);
  const Eigen::Vector3d goal_in_wall(8.0, 8.0, 1.5);  // between the legs: solid wall
  const RrtResult res = planner.plan(kStart, goal_in_wall, *map_);
  EXPECT_NE(res.status, RrtStatus::kSolved) << rrtStatusName(res.status);
  EXPECT_FALSE(res.stats.goal_valid);
  if (res.status == RrtStatus::kApproximate) {
    ASSERT_GE(res.waypoints.size(), 2U);
    EXPECT_GT(res.stats.goal_distance_m, 1.0);
    for (const auto& w : res.waypoints) EXPECT_TRUE(planner.isValid(w, field()));
  }
  EXPECT_GE(res.stats.iterations, static_cast<std::uint64_t>(opt.max_iterations));  // searched to the cap
}

TEST_F(RrtPlannerTest, GoalOutsideFlightBandIsNeverSolved) {
  RrtOptions opt = testOptions();
  opt.max_iterations = 2000;
  RrtPlanner planner(opt, 3);
  const RrtResult res = planner.plan(kStart, Eigen::Vector3d(14.5, 12.5, 2.9), *map_);
  EXPECT_NE(res.status, RrtStatus::kSolved);
  EXPECT_FALSE(res.stats.goal_valid);
}

TEST_F(RrtPlannerTest, StartTooCloseToWallIsReported) {
  RrtPlanner planner(testOptions(), 3);
  const RrtResult res = planner.plan(Eigen::Vector3d(2.5, 1.3, 1.5), kGoal, *map_);  // 0.3 m from the wall
  EXPECT_EQ(res.status, RrtStatus::kInvalidStart);
  EXPECT_TRUE(res.waypoints.empty());
  EXPECT_FALSE(res.usable());
}

TEST_F(RrtPlannerTest, TimeCapOnTheClockPassedEndsSearchEvenWithHugeIterationCap) {
  RrtOptions opt;
  opt.time_cap_ms = 5.0;
  opt.max_iterations = 100'000'000;
  RrtPlanner planner(opt, 5);
  const SteppingClock clock(core::kNsPerMs);  // 1 ms per reading
  const RrtResult res = planner.plan(kStart, Eigen::Vector3d(8.0, 8.0, 1.5), *map_, &clock);  // unreachable
  EXPECT_TRUE(res.stats.hit_time_cap);
  EXPECT_NE(res.status, RrtStatus::kSolved);
  // Read once at the start, then once per check: the 5 ms cap ends the search at the 5th.
  EXPECT_EQ(res.stats.iterations, 5U);
  EXPECT_GT(res.stats.solve_ms, 5.0);
}

TEST_F(RrtPlannerTest, WithoutAClockOnlyTheIterationCapEndsTheSearch) {
  RrtOptions capped = testOptions();
  capped.time_cap_ms = 1e-6;  // would expire at once on any clock
  RrtOptions uncapped = testOptions();
  uncapped.time_cap_ms = 0.0;
  RrtPlanner a(capped, 8);
  RrtPlanner b(uncapped, 8);
  for (const Eigen::Vector3d& goal : {kGoal, Eigen::Vector3d(8.0, 8.0, 1.5)}) {  // reachable, unreachable
    const RrtResult ra = a.plan(kStart, goal, *map_);
    const RrtResult rb = b.plan(kStart, goal, *map_);
    EXPECT_FALSE(ra.stats.hit_time_cap);
    EXPECT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.stats.iterations, rb.stats.iterations);
    ASSERT_EQ(ra.waypoints.size(), rb.waypoints.size());
    for (std::size_t i = 0; i < ra.waypoints.size(); ++i) EXPECT_EQ(ra.waypoints[i], rb.waypoints[i]);
    EXPECT_EQ(ra.stats.solve_ms, 0.0);  // no clock read
  }
  EXPECT_GT(a.plan(kStart, Eigen::Vector3d(8.0, 8.0, 1.5), *map_).stats.iterations,
            static_cast<std::uint64_t>(capped.max_iterations));
}


// One planning cycle's geometric front half, in the order the planning task calls it.
TEST_F(RrtPlannerTest, PipelineFeedsAHorizonPointInFreeSpace) {
  const PlanningOptions opt;
  RrtPlanner planner(opt.rrt, 11);  // no clock: iteration cap only
  const RrtResult rrt = planner.plan(kStart, kGoal, *map_);
  ASSERT_EQ(rrt.status, RrtStatus::kSolved);
  const SmoothedPath smooth = G2cbsSmoother(opt.smoothing).smooth(rrt.waypoints);
  const TimedPath timed(smooth, opt.speed);
  HorizonContext ctx;
  ctx.map = map_;
  ctx.goal_W = kGoal;
  ctx.time_horizon_s = opt.horizon.time_horizon_s;
  ctx.p_vehicle_W = kStart;
  const auto selector = makeHorizonSelector(opt.horizon);
  const HorizonPoint hp = selector->select(timed, ctx);
  ASSERT_GT(timed.duration(), opt.horizon.time_horizon_s);
  EXPECT_EQ(hp.rule, HorizonRule::kTimeHorizon);
  EXPECT_NEAR(hp.t_s, 1.0, 1e-12);
  EXPECT_GT(field().distance(hp.p_W.x(), hp.p_W.y()), 0.0);
  EXPECT_LT((timed.positionAt(timed.duration()) - kGoal).norm(), 1e-6);
  // The smoothed path cuts the RRT's corners, but here it stays clear of the walls.
  EXPECT_GT(timed.minClearance(field()), 0.0);
  EXPECT_LE(timed.length(), [&] {
    double l = 0.0;
    for (std::size_t i = 0; i + 1 < rrt.waypoints.size(); ++i) l += (rrt.waypoints[i + 1] - rrt.waypoints[i]).norm();
    return l;
  }() + 1e-9);
}

}  // namespace
}  // namespace aerobat::planning
