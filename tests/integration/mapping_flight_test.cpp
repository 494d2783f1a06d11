// Closed loop in a map the stack has never seen (thesis ch. 6): mission keys of the observed
// map and the horizon methods, a lockstep frontier-midpoint flight of the hallway with LIDAR,
// and a stereo flight whose map has its walls where the world has them.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/mapping_task.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"
#include "aerobat/core/config.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;

std::filesystem::path hallway() { return sourceDir() / "config/missions/hallway.yaml"; }

/// The ConfigError message of loading the hallway with `sets`, or "" when it loads.
std::string loadError(const std::vector<std::string>& sets) {
  try {
    (void)loadMission(hallway(), sets, 1);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MappingMission, ReadsObservedMapKeys) {
  const Mission m = loadMission(hallway(),
                                {"map=observed", "sensor=stereo", "planner.horizon=frontier_midpoint",
                                 "planner.prediction_s=0.05", "mapping.frontier_min_cells=7",
                                 "mapping.resolution_m=0.1"},
                                1);
  EXPECT_EQ(m.map, core::MapMode::kObserved);
  EXPECT_EQ(m.sensor, core::SensorKind::kStereo);
  EXPECT_EQ(m.nmpc.geometry.horizon.method, planning::HorizonMethod::kFrontierMidpoint);
  EXPECT_DOUBLE_EQ(m.prediction_s, 0.05);
  EXPECT_EQ(m.mapping.frontier.min_cells, 7);
  EXPECT_EQ(m.nmpc.frontier.search.min_cells, 7) << "the selectors search with the mission's frontier options";

  const Mission fp = loadMission(hallway(), {"map=observed", "planner.horizon=frontier_prediction"}, 1);
  EXPECT_DOUBLE_EQ(fp.prediction_s, 0.1) << "frontier_prediction plans on a predicted map by default";
  const Mission t = loadMission(hallway(), {"map=observed"}, 1);
  EXPECT_EQ(t.nmpc.geometry.horizon.method, planning::HorizonMethod::kTime);
  EXPECT_DOUBLE_EQ(t.prediction_s, 0.0);

  // The observed map's solver defaults: 32 iterations per round; cold starts with stereo, warm
  // with LIDAR (t); the mission can say otherwise; a known map keeps 15 and warm starts.
  EXPECT_EQ(t.nmpc.transcription.max_iterations, 32);
  EXPECT_TRUE(t.nmpc.transcription.warm_start);
  EXPECT_FALSE(m.nmpc.transcription.warm_start) << "stereo";
  EXPECT_TRUE(loadMission(hallway(), {"map=observed", "sensor=stereo", "planner.warm_start=true"}, 1)
                  .nmpc.transcription.warm_start);
  const Mission known = loadMission(hallway(), {"sensor=stereo"}, 1);
  EXPECT_TRUE(known.nmpc.transcription.warm_start);
  EXPECT_EQ(known.nmpc.transcription.max_iterations, 15);
  EXPECT_DOUBLE_EQ(t.nmpc.frontier.approach_time_s, 1.2);
}

TEST(MappingMission, RejectsBadValuesNamingKeyAndAllowedValues) {
  struct Case {
    std::vector<std::string> sets;
    std::string expect;
  };
  const Case cases[] = {
      {{"map=partial"}, "map: 'partial' is not allowed (allowed: known, observed)"},
      {{"sensor=sonar"}, "sensor: 'sonar' is not allowed (allowed: lidar, stereo)"},
      {{"planner.horizon=nearest"}, "planner.horizon: 'nearest' is not allowed"},
      {{"map=observed", "planner.prediction_s=-0.1"}, "planner.prediction_s"},
      {{"map=observed", "planner.prediction_s=abc"}, "planner.prediction_s: 'abc' is not a number"},
      {{"planner.prediction_s=0.1"}, "planner.prediction_s: map prediction needs map: observed"},
      {{"map=observed", "mapping.stereo_matcher=census"}, "mapping.stereo_matcher: 'census' is not allowed"},
      {{"map=observed", "mapping.resolution_m=0"}, "mapping.resolution_m"},
      {{"map=observed", "mapping.frontier_mincells=3"}, "mapping.frontier_mincells: unknown key"},
  };
  for (const auto& c : cases) {
    const std::string err = loadError(c.sets);
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.sets.back() << " -> '" << err << "'";
  }
}

/// Occupied cells of `log.map` and how many of them lie within `tol_m` of a true wall.
struct WallAgreement {
  std::size_t occupied = 0;
  std::size_t near_wall = 0;
  std::size_t free = 0;
};
WallAgreement wallAgreement(const Mission& m, const FlightLog& log, double tol_m) {
  WallAgreement a;
  const mapping::OccupancyGrid2D& g = log.map->grid();
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const mapping::CellState s = g.at(c, r);
      if (s == mapping::CellState::kFree) ++a.free;
      if (s != mapping::CellState::kOccupied) continue;
      ++a.occupied;
      const Eigen::Vector2d p = g.cellCenter(c, r);
      if (m.world->signedDistance(p.x(), p.y()) <= tol_m) ++a.near_wall;
    }
  }
  return a;
}

/// One quiet lockstep flight of `m`, its log kept.
RunSummary flyLockstep(const Mission& m, FlightLog& log) {
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  return flyMission(m, args, &log);
}

TEST(MappingFlight, LidarFrontierMidpointHallwayReachesTheGoal) {
  // Seed 2: one of the seeds this method reaches the goal with (the success rate is in
  // docs/results.md, Table 6.1); the test guards the closed loop, not the success rate.
  const Mission m = loadMission(hallway(), {"map=observed", "sensor=lidar", "planner.horizon=frontier_midpoint"}, 2);
  FlightLog log;
  const RunSummary s = flyLockstep(m, log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_TRUE(s.success);
  EXPECT_GT(s.min_clearance_m, m.airframe.collision_radius_m);
  // The map was built as it flew: published at the mapping rate (≥ 10 Hz), and the tree kept.
  EXPECT_TRUE(s.observed_map);
  EXPECT_GE(s.map_updates, static_cast<long long>(10.0 * s.flight_time_s));
  ASSERT_TRUE(log.observed_tree);
  EXPECT_GT(log.observed_tree->leafCount(), 1000u);
  ASSERT_TRUE(log.map);
  EXPECT_GT(log.map->grid().count(mapping::CellState::kUnknown), 0u) << "the map is observed, not the world";
  const WallAgreement a = wallAgreement(m, log, 0.15);
  EXPECT_GT(a.occupied, 500u);
  EXPECT_GE(a.near_wall, a.occupied * 98 / 100) << "LIDAR endpoints land on the true walls";
}

TEST(MappingFlight, LidarFrontierMidpointFindsTheWayRoundAThickWall) {
  // u_turn: the goal lies 7 m south of the start, behind a 3.5 m wall the forward sensor
  // cannot see. Through unknown space counted as free the RRT to the goal cuts through that
  // wall or turns back behind the start, so the thesis' choice (frontier_choice rrt) collides
  // here (docs/mapping.md, frontier choice by cost). The cost chooser keeps to the corridor,
  // and the known-space field keeps every plan in seen free space.
  const Mission m = loadMission((sourceDir() / "config/missions/u_turn.yaml").string(),
                                {"map=observed", "sensor=lidar", "planner.horizon=frontier_midpoint"}, 1);
  ASSERT_TRUE(m.nmpc.known_space);
  ASSERT_TRUE(m.nmpc.frontier_cost_choice);
  FlightLog log;
  const RunSummary s = flyLockstep(m, log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_GT(s.min_clearance_m, m.airframe.collision_radius_m);
}

TEST(MappingFlight, StereoFrontierMidpointColdStartsRoundTheUTurn) {
  // Stereo sees the end of the thick wall late. With warm starts (the previous plan shifted in
  // time) this seed aimed at that wall end and flew into it; seeded from the RRT guide every
  // cycle it turns round the wall (docs/mapping.md, seeds and figures behind the tests).
  const Mission m = loadMission((sourceDir() / "config/missions/u_turn.yaml").string(),
                                {"map=observed", "sensor=stereo", "planner.horizon=frontier_midpoint"}, 5);
  ASSERT_FALSE(m.nmpc.transcription.warm_start);
  FlightLog log;
  const RunSummary s = flyLockstep(m, log);
  std::printf("u_turn stereo seed 5: %s after %.2f s, %lld/%lld solves feasible, min clearance %.2f m\n",
              std::string(core::name(s.outcome)).c_str(), s.flight_time_s, s.feasible, s.solves, s.min_clearance_m);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_GT(s.min_clearance_m, m.airframe.collision_radius_m + 0.2);
  EXPECT_GE(s.feasible * 10, s.solves * 9) << "at least 90 % of the solves feasible";
}

TEST(MappingFlight, StereoObservedMapHasOccupiedCellsAtTheTrueWalls) {
  // A short flight down the first straight and into the first corner: enough frames for a map.
  const Mission m = loadMission(
      hallway(), {"map=observed", "sensor=stereo", "planner.horizon=frontier_midpoint", "time_limit_s=5"}, 1);
  FlightLog log;
  const RunSummary s = flyLockstep(m, log);
  EXPECT_NE(s.outcome, core::Outcome::kCollided);
  EXPECT_GE(s.map_updates, static_cast<long long>(10.0 * s.flight_time_s));
  ASSERT_TRUE(log.map);
  ASSERT_TRUE(log.observed_tree);
  const WallAgreement a = wallAgreement(m, log, 0.3);
  EXPECT_GT(a.occupied, 100u) << "the stereo pipeline saw walls";
  EXPECT_GE(a.near_wall, a.occupied * 9 / 10) << "occupied cells within a voxel leaf of a true wall";
  EXPECT_GT(a.free, 2000u) << "free space carved along the rays";
}

}  // namespace
}  // namespace aerobat::apps
