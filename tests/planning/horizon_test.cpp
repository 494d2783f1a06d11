#include "aerobat/planning/horizon_time_selector.hpp"

#include <string>

#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"
#include "aerobat/planning/g2cbs_smoother.hpp"
#include "aerobat/planning/planning_options.hpp"

namespace aerobat::planning {
namespace {

using V = Eigen::Vector3d;

TimedPath timed(const std::vector<V>& w) {
  const G2cbsSmoother smoother(SmoothingOptions{});
  return TimedPath(smoother.smooth(w), SpeedOptions{});
}

HorizonContext context(const V& goal, double t_h = 1.0) {
  HorizonContext c;
  c.goal_W = goal;
  c.time_horizon_s = t_h;
  return c;
}

TEST(TimeHorizonSelector, LongPathGivesThePointAtTH) {
  const std::vector<V> w = {{0, 0, 1.5}, {8, 0, 1.5}, {8, 6, 1.5}};
  const TimedPath path = timed(w);
  ASSERT_GT(path.duration(), 1.0);
  TimeHorizonSelector selector;
  const HorizonPoint hp = selector.select(path, context(w.back()));
  EXPECT_EQ(hp.rule, HorizonRule::kTimeHorizon);
  EXPECT_DOUBLE_EQ(hp.t_s, 1.0);
  // Straight first 7.2 m at v_max = 5 m/s: 5 m along x after 1 s.
  EXPECT_LT((hp.p_W - V(5, 0, 1.5)).norm(), 1e-9);
  EXPECT_LT((hp.v_W - V(5, 0, 0)).norm(), 1e-9);
  EXPECT_NEAR(hp.s_m, 5.0, 1e-9);
  EXPECT_LT((hp.p_W - path.positionAt(1.0)).norm(), 1e-12);
}

TEST(TimeHorizonSelector, HorizonInsideACornerUsesTheCurvedSpeed) {
  const std::vector<V> w = {{0, 0, 1.5}, {8, 0, 1.5}, {8, 6, 1.5}};
  const TimedPath path = timed(w);
  TimeHorizonSelector selector;
  const double t_corner = path.tAt(7.8);  // inside the spirals
  const HorizonPoint hp = selector.select(path, context(w.back(), t_corner));
  EXPECT_EQ(hp.rule, HorizonRule::kTimeHorizon);
  EXPECT_NEAR(hp.t_s, t_corner, 1e-12);
  EXPECT_LT(hp.v_W.norm(), 5.0);
  EXPECT_NEAR(hp.v_W.norm(), path.speedAt(t_corner), 1e-12);
  EXPECT_NEAR(hp.s_m, 7.8, 1e-9);
}

TEST(TimeHorizonSelector, ShortPathGivesTheGoal) {
  const std::vector<V> w = {{0, 0, 1.5}, {2, 0, 1.5}, {2, 1, 1.5}};
  const TimedPath path = timed(w);
  ASSERT_LT(path.duration(), 1.0);
  TimeHorizonSelector selector;
  const HorizonPoint hp = selector.select(path, context(w.back()));
  EXPECT_EQ(hp.rule, HorizonRule::kGoal);
  EXPECT_LT((hp.p_W - w.back()).norm(), 1e-12);
  EXPECT_NEAR(hp.t_s, path.duration(), 1e-12);
  EXPECT_NEAR(hp.s_m, path.length(), 1e-12);
  EXPECT_GT(hp.v_W.normalized().dot(V::UnitY()), 1.0 - 1e-9);
}

TEST(TimeHorizonSelector, ShortPathEndingAwayFromTheGoalSaysSo) {
  const std::vector<V> w = {{0, 0, 1.5}, {2, 0, 1.5}};
  const TimedPath path = timed(w);  // e.g. an approximate RRT that stopped short
  TimeHorizonSelector selector;
  const HorizonPoint hp = selector.select(path, context(V(10, 0, 1.5)));
  EXPECT_EQ(hp.rule, HorizonRule::kPathEnd);
  EXPECT_LT((hp.p_W - w.back()).norm(), 1e-12);
}

TEST(HorizonSelector, FactoryBuildsTimeAndRejectsUnimplementedMethods) {
  HorizonOptions o;
  const auto time = makeHorizonSelector(o);
  ASSERT_NE(time, nullptr);
  EXPECT_EQ(time->method(), HorizonMethod::kTime);
  o.method = HorizonMethod::kFrontierMidpoint;
  EXPECT_THROW((void)makeHorizonSelector(o), core::ConfigError);
  o.method = HorizonMethod::kFrontierPrediction;
  EXPECT_THROW((void)makeHorizonSelector(o), core::ConfigError);
}

// --- PlanningOptions (the `planner:` block) ---

TEST(PlanningOptions, DefaultsFollowTheThesis) {
  const PlanningOptions o;
  EXPECT_DOUBLE_EQ(o.rrt.goal_bias, 0.1);
  EXPECT_DOUBLE_EQ(o.smoothing.kappa_max, 2.0);
  EXPECT_DOUBLE_EQ(o.horizon.time_horizon_s, 1.0);
  EXPECT_EQ(o.horizon.method, HorizonMethod::kTime);
  const std::string text = o.describe();
  EXPECT_NE(text.find("goal_bias 0.1"), std::string::npos);
  EXPECT_NE(text.find("kappa_max 2"), std::string::npos);
}

TEST(PlanningOptions, ReadsItsKeysAndLeavesTheOthers) {
  const auto root = core::ConfigNode::parse(R"(
planner:
  rate_hz: 5
  knots: 10
  rrt_goal_bias: 0.2
  rrt_radius_m: 0.4
  rrt_time_cap_ms: 15
  rrt_max_iterations: 800
  z_min_m: 0.5
  z_max_m: 2.5
  kappa_max: 3.0
  v_max_mps: 6.0
  v_min_mps: 2.5
  speed_curvature_gain: 0.8
  horizon: frontier_midpoint
  time_horizon_s: 0.8
)", "mission.yaml");
  const core::ConfigNode planner = root.child("planner");
  const PlanningOptions o = PlanningOptions::fromConfig(planner);
  EXPECT_DOUBLE_EQ(o.rrt.goal_bias, 0.2);
  EXPECT_DOUBLE_EQ(o.rrt.radius_m, 0.4);
  EXPECT_DOUBLE_EQ(o.rrt.time_cap_ms, 15.0);
  EXPECT_EQ(o.rrt.max_iterations, 800);
  EXPECT_DOUBLE_EQ(o.rrt.z_min_m, 0.5);
  EXPECT_DOUBLE_EQ(o.rrt.z_max_m, 2.5);
  EXPECT_DOUBLE_EQ(o.smoothing.kappa_max, 3.0);
  EXPECT_DOUBLE_EQ(o.speed.v_max_mps, 6.0);
  EXPECT_DOUBLE_EQ(o.speed.v_min_mps, 2.5);
  EXPECT_DOUBLE_EQ(o.speed.curvature_gain, 0.8);
  EXPECT_EQ(o.horizon.method, HorizonMethod::kFrontierMidpoint);
  EXPECT_DOUBLE_EQ(o.horizon.time_horizon_s, 0.8);
  // rate_hz and knots belong to other readers: still unknown until they read them.
  try {
    root.rejectUnknownKeys();
    FAIL() << "expected rate_hz/knots to be reported unread";
  } catch (const core::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(msg.find("planner.knots") != std::string::npos || msg.find("planner.rate_hz") != std::string::npos)
        << msg;
  }
  (void)planner.getNumber("rate_hz", 5.0, 0.1, 100.0);
  (void)planner.getInt("knots", 10, 2, 100);
  EXPECT_NO_THROW(root.rejectUnknownKeys());
}

TEST(PlanningOptions, EmptyBlockGivesDefaults) {
  const auto root = core::ConfigNode::parse("{}", "mission.yaml");
  const PlanningOptions o = PlanningOptions::fromConfig(root.child("planner"));
  EXPECT_DOUBLE_EQ(o.rrt.goal_bias, PlanningOptions{}.rrt.goal_bias);
  EXPECT_EQ(o.rrt.max_iterations, PlanningOptions{}.rrt.max_iterations);
}

std::string errorFor(const std::string& yaml) {
  const auto root = core::ConfigNode::parse(yaml, "m.yaml");
  try {
    (void)PlanningOptions::fromConfig(root.child("planner"));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlanningOptions, BadValuesNameFileKeyAndAllowedValues) {
  EXPECT_NE(errorFor("planner: {horizon: frontr}").find("m.yaml: planner.horizon: 'frontr' is not allowed "
                                                          "(allowed: time, frontier_midpoint, frontier_prediction)"),
            std::string::npos);
  EXPECT_NE(errorFor("planner: {rrt_goal_bias: 1.5}").find("planner.rrt_goal_bias"), std::string::npos);
  EXPECT_NE(errorFor("planner: {kappa_max: 0}").find("planner.kappa_max"), std::string::npos);
  EXPECT_NE(errorFor("planner: {rrt_max_iterations: 0}").find("planner.rrt_max_iterations"), std::string::npos);
  EXPECT_NE(errorFor("planner: {v_max_mps: fast}").find("planner.v_max_mps: 'fast' is not a number"),
            std::string::npos);
  EXPECT_NE(errorFor("planner: {z_min_m: 2.0, z_max_m: 1.0}").find("planner.z_max_m"), std::string::npos);
  EXPECT_NE(errorFor("planner: {v_min_mps: 6.0, v_max_mps: 5.0}").find("planner.v_min_mps"), std::string::npos);
  EXPECT_NE(errorFor("planner: {time_horizon_s: -1}").find("planner.time_horizon_s"), std::string::npos);
  EXPECT_EQ(errorFor("planner: {rrt_time_cap_ms: 0}"), "");  // 0 = no wall-clock cap
}

}  // namespace
}  // namespace aerobat::planning
