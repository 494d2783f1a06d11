#include "aerobat/planning/horizon_frontier_midpoint_selector.hpp"
#include "aerobat/planning/horizon_frontier_prediction_selector.hpp"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/planning/g2cbs_smoother.hpp"
#include "aerobat/planning/horizon_frontier_crossing.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;
using V = Eigen::Vector3d;

TimedPath timed(const std::vector<V>& w) {
  const G2cbsSmoother smoother(SmoothingOptions{});
  return TimedPath(smoother.smooth(w), SpeedOptions{});
}

/// 30 m × 10 m at 0.1 m: a corridor y in [2, 8] walled above and below, observed (free) up to
/// x = known_x and unknown beyond; optionally unknown only over y in [unknown_y0, unknown_y1]
/// past known_x (the rest of that end known free).
OccupancyGrid2D corridor(double known_x, double unknown_y0 = 2.0, double unknown_y1 = 8.0) {
  OccupancyGrid2D g(300, 100, 0.1, Eigen::Vector2d::Zero(), CellState::kOccupied);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const Eigen::Vector2d p = g.cellCenter(c, r);
      if (p.y() < 2.0 || p.y() > 8.0) continue;
      const bool unknown = p.x() > known_x && p.y() > unknown_y0 && p.y() < unknown_y1;
      g.set(c, r, unknown ? CellState::kUnknown : CellState::kFree);
    }
  }
  return g;
}

HorizonContext contextFor(const OccupancyGrid2D& grid, const V& goal, const V& vehicle) {
  HorizonContext c;
  c.map = mapping::MapSnapshot::build(grid, mapping::UnknownPolicy::kFree, 0, 1);
  c.goal_W = goal;
  c.p_vehicle_W = vehicle;
  c.time_horizon_s = 1.0;
  return c;
}

const V kStart(1.0, 5.0, 1.5);
const V kGoal(28.0, 5.0, 1.5);

/// The selectors as thesis Algorithm 3 has them: no horizon cap, no approach-speed cap, no
/// intersection slide (the mission defaults switch all three on; each has its own test).
FrontierHorizonOptions thesisOptions() {
  FrontierHorizonOptions o;
  o.max_horizon_s = 0.0;
  o.approach_time_s = 0.0;
  o.intersection_clearance_m = 0.0;
  return o;
}

TEST(FrontierHorizonOptions, MissionDefaultsAreTheStructDefaultsAndReadTheirKeys) {
  const FrontierHorizonOptions d;
  EXPECT_DOUBLE_EQ(d.max_horizon_s, 1.5);
  EXPECT_DOUBLE_EQ(d.approach_time_s, 1.2);
  EXPECT_DOUBLE_EQ(d.intersection_clearance_m, 1.0);
  const core::ConfigNode planner =
      core::ConfigNode::parse("{frontier_max_horizon_s: 2, frontier_approach_time_s: 0}", "test");
  FrontierHorizonOptions o;
  o.readConfig(planner);
  EXPECT_DOUBLE_EQ(o.max_horizon_s, 2.0);
  EXPECT_DOUBLE_EQ(o.approach_time_s, 0.0);
  EXPECT_DOUBLE_EQ(o.intersection_clearance_m, 1.0);
  const core::ConfigNode bad = core::ConfigNode::parse("{frontier_approach_time_s: -1}", "test");
  EXPECT_THROW(o.readConfig(bad), core::ConfigError);
}

TEST(FrontierMidpointSelector, PathCrossingAFrontierGoesToItsMidpoint) {
  const OccupancyGrid2D grid = corridor(10.0);  // frontier cells: column x in [9.9, 10), y in [2, 8]
  const TimedPath path = timed({kStart, kGoal});
  HorizonContext ctx = contextFor(grid, kGoal, kStart);
  FrontierMidpointSelector selector(thesisOptions());
  const HorizonPoint hp = selector.select(path, ctx);
  EXPECT_EQ(hp.rule, HorizonRule::kFrontierMidpoint);
  EXPECT_NEAR(hp.p_W.x(), 9.95, 1e-9);
  EXPECT_NEAR(hp.p_W.y(), 5.0, 1e-9);  // the mean of the column of frontier cells
  EXPECT_NEAR(hp.p_W.z(), 1.5, 1e-9);
  // Velocity along the path where it crosses; time and arc length of the crossing.
  EXPECT_NEAR(hp.s_m, 8.9, 0.03);  // the path enters the frontier cell at x = 9.9
  EXPECT_LT((hp.v_W - path.velocityAt(hp.t_s)).norm(), 1e-12);
  EXPECT_GT(hp.v_W.normalized().x(), 0.999);
  // Far beyond the time horizon (5 m at 1 s): the frontier wins, as in Algorithm 3.
  EXPECT_GT(hp.t_s, 1.0);
}

TEST(FrontierMidpointSelector, GoesToTheFrontiersMiddleNotWhereThePathCrossesIt) {
  const OccupancyGrid2D grid = corridor(10.0);
  const V start(1.0, 3.0, 1.5);
  const V goal(28.0, 3.0, 1.5);
  const TimedPath low = timed({start, goal});  // crosses the frontier 2 m below its middle
  FrontierMidpointSelector selector(thesisOptions());
  const HorizonPoint hp = selector.select(low, contextFor(grid, goal, start));
  EXPECT_EQ(hp.rule, HorizonRule::kFrontierMidpoint);
  EXPECT_NEAR(hp.p_W.x(), 9.95, 1e-9);
  EXPECT_NEAR(hp.p_W.y(), 5.0, 1e-9);
}

TEST(FrontierMidpointSelector, MeanOutsideFreeSpaceFallsBackToTheGroupsNearestCell) {
  // Past x = 10 only y in [2, 4.5] is unknown: the frontier is an L (the column at x = 9.95
  // and the row above the block, 20 m long) whose mean lies inside the unknown block.
  const OccupancyGrid2D grid = corridor(10.0, 2.0, 4.5);
  FrontierMidpointSelector selector(thesisOptions());
  const TimedPath along = timed({kStart, kGoal});
  // y = 5 passes 0.5 m above the block: its frontier cells (y < 4.6) are never entered.
  EXPECT_EQ(selector.select(along, contextFor(grid, kGoal, kStart)).rule, HorizonRule::kTimeHorizon);

  const V start(1.0, 3.0, 1.5);
  const V goal(28.0, 3.0, 1.5);
  const HorizonPoint hp = selector.select(timed({start, goal}), contextFor(grid, goal, start));
  EXPECT_EQ(hp.rule, HorizonRule::kFrontierMidpoint);
  const mapping::FrontierSet f = mapping::FrontierSearch().find(grid, start.head<2>());
  ASSERT_EQ(f.groups.size(), 1U);
  const mapping::FrontierGroup& g = f.groups[0];
  EXPECT_EQ(grid.at(grid.worldToCell(g.mean_W)), CellState::kUnknown);
  const Eigen::Vector2d fallback = grid.cellCenter(g.nearest_to_mean);
  EXPECT_NEAR(hp.p_W.x(), fallback.x(), 1e-9);
  EXPECT_NEAR(hp.p_W.y(), fallback.y(), 1e-9);
  EXPECT_EQ(grid.at(g.nearest_to_mean), CellState::kFree);
}

TEST(FrontierMidpointSelector, PathInKnownSpaceGetsTheTimeHorizonPoint) {
  const OccupancyGrid2D grid = corridor(40.0);  // all known
  const TimedPath path = timed({kStart, kGoal});
  const HorizonContext ctx = contextFor(grid, kGoal, kStart);
  FrontierMidpointSelector selector(thesisOptions());
  TimeHorizonSelector time;
  const HorizonPoint hp = selector.select(path, ctx);
  const HorizonPoint ref = time.select(path, ctx);
  EXPECT_EQ(hp.rule, HorizonRule::kTimeHorizon);
  EXPECT_LT((hp.p_W - ref.p_W).norm(), 1e-12);
  EXPECT_LT((hp.v_W - ref.v_W).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(hp.t_s, ref.t_s);
  // Without any map there is nothing to look at either.
  HorizonContext bare;
  bare.goal_W = kGoal;
  EXPECT_EQ(selector.select(path, bare).rule, HorizonRule::kTimeHorizon);
}

TEST(FrontierMidpointSelector, UsesTheFrontiersItIsGiven) {
  const OccupancyGrid2D grid = corridor(10.0);
  const TimedPath path = timed({kStart, kGoal});
  HorizonContext ctx = contextFor(grid, kGoal, kStart);
  FrontierMidpointSelector selector(thesisOptions());
  const HorizonPoint searched = selector.select(path, ctx);
  ctx.frontiers = std::make_shared<const mapping::FrontierSet>(mapping::FrontierSearch().find(grid, kStart.head<2>()));
  const HorizonPoint given = selector.select(path, ctx);
  EXPECT_LT((given.p_W - searched.p_W).norm(), 1e-12);
  // Given frontiers that have no group (e.g. all dropped as small): no crossing.
  auto none = std::make_shared<mapping::FrontierSet>(*ctx.frontiers);
  none->groups.clear();
  std::fill(none->labels.begin(), none->labels.end(), mapping::FrontierSet::kNoGroup);
  ctx.frontiers = none;
  EXPECT_EQ(selector.select(path, ctx).rule, HorizonRule::kTimeHorizon);
}

TEST(FrontierMidpointSelector, StepIntoUnknownNextToAGroupCountsAsACrossing) {
  const OccupancyGrid2D grid = corridor(10.0);
  const TimedPath path = timed({kStart, kGoal});
  auto f = std::make_shared<mapping::FrontierSet>(mapping::FrontierSearch().find(grid, kStart.head<2>()));
  // Remove the labels on the path's row so the path skips from known free into unknown.
  for (int r = 45; r <= 54; ++r) f->labels[grid.index(99, r)] = mapping::FrontierSet::kNoGroup;
  FrontierHorizonOptions o = thesisOptions();
  o.unknown_group_radius_m = 0.6;
  const std::optional<FrontierCrossing> x = findFrontierCrossing(path, grid, *f, o);
  ASSERT_TRUE(x.has_value());
  EXPECT_TRUE(x->via_unknown);
  EXPECT_EQ(x->group, 0);
  EXPECT_LT(path.samples()[x->sample].p_W.x(), 10.0);  // the last sample in known space
  o.unknown_group_radius_m = 0.2;  // no group that close: a sensing gap, the walk goes on
  EXPECT_FALSE(findFrontierCrossing(path, grid, *f, o).has_value());
}

TEST(FrontierMidpointSelector, IgnoresTheVehiclesOwnFrontierCells) {
  // Just after start-up: the vehicle's cell is on the frontier (unknown right behind it).
  OccupancyGrid2D grid = corridor(10.0);
  for (int r = 20; r < 80; ++r) {
    for (int c = 0; c < 9; ++c) grid.set(c, r, CellState::kUnknown);
  }
  const TimedPath path = timed({kStart, kGoal});
  FrontierMidpointSelector selector(thesisOptions());
  const HorizonPoint hp = selector.select(path, contextFor(grid, kGoal, kStart));
  EXPECT_EQ(hp.rule, HorizonRule::kFrontierMidpoint);
  EXPECT_NEAR(hp.p_W.x(), 9.95, 1e-9);  // the frontier ahead, not the one the vehicle sits on
}

TEST(FrontierPredictionSelector, HorizonIsWhereThePredictedPathCrossesTheCurrentFrontier) {
  // Current map: known up to x = 10 but only for y in [4.5, 8] beyond 10 m (unknown below):
  // the frontier is an L whose mean lies off the path. The prediction says the way on is at
  // y = 3; the predicted-map path goes there.
  const OccupancyGrid2D current = corridor(10.0, 2.0, 4.5);
  const OccupancyGrid2D predicted = corridor(40.0);
  const V start(1.0, 3.0, 1.5);
  const V goal(28.0, 3.0, 1.5);
  const TimedPath path = timed({start, goal});
  HorizonContext ctx = contextFor(predicted, goal, start);
  ctx.current_grid = &current;
  FrontierPredictionSelector selector(thesisOptions());
  const HorizonPoint hp = selector.select(path, ctx);
  EXPECT_EQ(hp.rule, HorizonRule::kFrontierIntersection);
  EXPECT_NEAR(hp.p_W.x(), 9.9, 0.03);  // on the path, entering the frontier column
  EXPECT_NEAR(hp.p_W.y(), 3.0, 1e-9);
  EXPECT_LT((hp.p_W - path.positionAt(hp.t_s)).norm(), 1e-12);
  EXPECT_LT((hp.v_W - path.velocityAt(hp.t_s)).norm(), 1e-12);
  EXPECT_EQ(current.at(current.worldToCell(hp.p_W.head<2>())), CellState::kFree);  // in known space

  // The midpoint method on the same path goes to the L's mean instead.
  FrontierMidpointSelector midpoint;
  const HorizonPoint mid = midpoint.select(path, ctx);
  EXPECT_GT((mid.p_W - hp.p_W).norm(), 0.3);

  // The predicted path never leaves known space of the current map: time horizon.
  HorizonContext known = contextFor(predicted, goal, start);
  known.current_grid = &predicted;
  EXPECT_EQ(selector.select(path, known).rule, HorizonRule::kTimeHorizon);
}

TEST(FrontierPredictionSelector, IntersectionNextToAWallSlidesAlongTheFrontierToClearance) {
  // The predicted-map path runs 0.5 m from the lower wall (y = 2) and crosses the frontier at
  // x = 10 there. With intersection_clearance_m = 1, the horizon is the frontier cell nearest
  // to that crossing with 1 m of clearance in the predicted map: the first one up the column.
  const OccupancyGrid2D current = corridor(10.0);
  const OccupancyGrid2D predicted = corridor(40.0);
  const V start(1.0, 2.5, 1.5);
  const V goal(28.0, 2.5, 1.5);
  const TimedPath path = timed({start, goal});
  HorizonContext ctx = contextFor(predicted, goal, start);
  ctx.current_grid = &current;
  const HorizonPoint on_path = FrontierPredictionSelector(thesisOptions()).select(path, ctx);  // slide off
  ASSERT_EQ(on_path.rule, HorizonRule::kFrontierIntersection);
  EXPECT_NEAR(on_path.p_W.y(), 2.5, 1e-9);

  FrontierHorizonOptions o = thesisOptions();
  o.intersection_clearance_m = 1.0;
  const HorizonPoint hp = FrontierPredictionSelector(o).select(path, ctx);
  ASSERT_EQ(hp.rule, HorizonRule::kFrontierIntersection);
  EXPECT_NEAR(hp.p_W.x(), on_path.p_W.x(), 0.1);  // the same frontier column
  const mapping::DistanceField2D& field = ctx.map->distanceField();
  EXPECT_GE(field.distance(hp.p_W.head<2>()), 1.0);
  EXPECT_LT(field.distance(hp.p_W.head<2>() - Eigen::Vector2d(0.0, 0.1)), 1.0);  // the nearest such cell
  EXPECT_GT(hp.p_W.y(), 2.9);
  EXPECT_EQ(current.at(current.worldToCell(hp.p_W.head<2>())), CellState::kFree);
  EXPECT_DOUBLE_EQ(hp.t_s, on_path.t_s);  // the crossing's time and speed
  EXPECT_LT((hp.v_W - on_path.v_W).norm(), 1e-12);
}

TEST(HorizonSelector, FactoryWithFrontierOptionsBuildsEveryMethod) {
  HorizonOptions o;
  const FrontierHorizonOptions f;
  EXPECT_EQ(makeHorizonSelector(o, f)->method(), HorizonMethod::kTime);
  o.method = HorizonMethod::kFrontierMidpoint;
  EXPECT_EQ(makeHorizonSelector(o, f)->method(), HorizonMethod::kFrontierMidpoint);
  o.method = HorizonMethod::kFrontierPrediction;
  EXPECT_EQ(makeHorizonSelector(o, f)->method(), HorizonMethod::kFrontierPrediction);
}

}  // namespace
}  // namespace aerobat::planning
