// The procedural world generator (issue #19): determinism, the classes it makes, and the
// fairness of every route, checked on the written files through the project's own loaders
// (sim::World for the PGM, loadMission for the mission), not through the generator's code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/worlds_command.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/sim/world.hpp"
#include "aerobat/worlds/turn_radius.hpp"
#include "aerobat/worlds/world_generator.hpp"

namespace aerobat::worlds {
namespace {

namespace fs = std::filesystem;

fs::path sourceDir() {
  const char* d = std::getenv("AEROBAT_SOURCE_DIR");
  return d ? fs::path(d) : fs::current_path();
}

std::string airframe() { return (sourceDir() / "config/airframes/edge540.yaml").string(); }

std::string readBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Generate `count` worlds from `seed` into a fresh folder.
fs::path generate(const std::string& name, unsigned long seed, long count) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  apps::WorldsArgs a;
  a.seed = seed;
  a.count = count;
  a.out_dir = dir.string();
  a.airframe = airframe();
  EXPECT_EQ(apps::worldsCommand(a), 0);
  return dir;
}

std::string worldName(unsigned long seed) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "world_%04lu", seed);
  return buf;
}

struct PathPoint {
  double s, x, y;
};

std::vector<PathPoint> readPath(const fs::path& csv) {
  std::vector<PathPoint> pts;
  std::ifstream f(csv);
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;
    PathPoint p{};
    char c1 = 0, c2 = 0;
    std::istringstream is(line);
    is >> p.s >> c1 >> p.x >> c2 >> p.y;
    pts.push_back(p);
  }
  return pts;
}

/// Radius of the circle through three points (inf when they are collinear).
double circumradius(const PathPoint& a, const PathPoint& b, const PathPoint& c) {
  const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y),
               ca = std::hypot(a.x - c.x, a.y - c.y);
  const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  return area2 < 1e-9 ? std::numeric_limits<double>::infinity() : ab * bc * ca / (2.0 * area2);
}

TEST(TurnRadius, BankLimitedRadiusOfTheEdge540GrowsWithSpeed) {
  const auto a = model::loadAirframe(airframe());
  const TurnRadius r5 = minTurnRadius(a, 5.0);
  const TurnRadius r6 = minTurnRadius(a, 6.0);
  const TurnRadius r8 = minTurnRadius(a, 8.0);
  EXPECT_GT(r6.radius_m, r5.radius_m);
  EXPECT_GT(r8.radius_m, r6.radius_m);
  // r = v² / (g tan φ) with cos φ = 1 / n.
  EXPECT_NEAR(r6.radius_m, 36.0 / (9.81 * std::sqrt(r6.load_factor * r6.load_factor - 1.0)), 1e-9);
  EXPECT_GT(r6.load_factor, 1.0);
  EXPECT_GT(r6.radius_m, 0.5);  // not tighter than the planner's κ_max = 2 m⁻¹ at 6 m/s
  EXPECT_EQ(minTurnRadius(a, 6.0, 3.0).radius_m, 3.0);  // a floor above it wins
}

TEST(WorldGenerator, SameSeedGivesByteIdenticalFilesAndOtherSeedsDiffer) {
  const fs::path a = generate("gen_a", 7, 3);
  const fs::path b = generate("gen_b", 7, 3);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    EXPECT_EQ(readBytes(e.path()), readBytes(b / rel)) << rel;
    ++files;
  }
  EXPECT_EQ(files, 3 * 4 + 2 + 1);  // four files per world, the index twice, the airframe
  // Seeds 7..9 and 8..10 share worlds 8 and 9: the same bytes, whatever the first seed.
  const fs::path c = generate("gen_c", 8, 3);
  EXPECT_EQ(readBytes(a / "world_0008.pgm"), readBytes(c / "world_0008.pgm"));
  EXPECT_EQ(readBytes(a / "world_0009.mission.yaml"), readBytes(c / "world_0009.mission.yaml"));
  EXPECT_NE(readBytes(a / "world_0007.pgm"), readBytes(a / "world_0008.pgm"));
}

TEST(WorldGenerator, EveryClassAppearsOverThirtySeeds) {
  const fs::path dir = generate("gen_classes", 1, 30);
  std::set<std::string> seen;
  for (unsigned long s = 1; s <= 30; ++s) {
    const apps::Mission m = apps::loadMission(dir / (worldName(s) + ".mission.yaml"), {});
    seen.insert(m.tags.begin(), m.tags.end());
  }
  for (const char* tag : {"turn", "dogleg_45", "wide_s", "room", "pillar_in_line", "room_exit_off_goal", "dead_end",
                          "t_junction", "loop", "loop_at_start", "narrow", "turn_30_60", "turn_60_105", "turn_105_135"}) {
    EXPECT_TRUE(seen.count(tag)) << tag;
  }
}

// Every route of seeds 1..30 and 1000..1029, measured on the PGM as sim::World loads it: its
// arcs no tighter than the airframe's minimum turn radius at start.speed, its clearance at
// least the collision radius + 0.3 m, from start to goal.
TEST(WorldGenerator, EveryRouteKeepsTheTurnRadiusAndTheClearanceOnTheLoadedWorld) {
  const auto air = model::loadAirframe(airframe());
  const double r_min = minTurnRadius(air, 6.0).radius_m;
  const double clearance = air.collision_radius_m + 0.3;
  for (const unsigned long first : {1UL, 1000UL}) {
    const fs::path dir = generate("gen_fair_" + std::to_string(first), first, 30);
    for (unsigned long s = first; s < first + 30; ++s) {
      const std::string name = worldName(s);
      const apps::Mission m = apps::loadMission(dir / (name + ".mission.yaml"), {});
      const sim::World w = sim::World::loadFile(dir / (name + ".yaml"));
      const auto path = readPath(dir / (name + ".path.csv"));
      ASSERT_GT(path.size(), 100u) << name;
      EXPECT_NEAR(path.front().x, m.start.position_W.x(), 1e-3) << name;
      EXPECT_NEAR(path.front().y, m.start.position_W.y(), 1e-3) << name;
      EXPECT_NEAR(path.back().x, m.goal.position_W.x(), 1e-3) << name;
      EXPECT_NEAR(path.back().y, m.goal.position_W.y(), 1e-3) << name;
      EXPECT_EQ(m.start.speed_mps, 6.0);
      double worst_clearance = 1e9, worst_radius = 1e9;
      for (std::size_t k = 0; k < path.size(); ++k) {
        worst_clearance = std::min(worst_clearance, w.signedDistance(path[k].x, path[k].y));
        // Samples 0.1 m apart, written to 0.1 mm: judge the radius over ~0.5 m chords.
        if (k >= 5 && k + 5 < path.size()) {
          worst_radius = std::min(worst_radius, circumradius(path[k - 5], path[k], path[k + 5]));
        }
      }
      EXPECT_GE(worst_clearance, clearance) << name;
      EXPECT_GE(worst_radius, 0.99 * r_min) << name;
      // Consecutive samples are close: the path is continuous, start to goal.
      for (std::size_t k = 1; k < path.size(); ++k) {
        ASSERT_LT(std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y), 0.11) << name << " sample " << k;
      }
      EXPECT_GT(m.time_limit_s, path.back().s / 6.0);
      EXPECT_TRUE(m.world->wallTexture().full()) << name;
    }
  }
}

TEST(WorldsCommand, BadArgumentsAreOneLineErrors) {
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{}, "expected the action 'generate'"},
      {{"make"}, "expected the action 'generate'"},
      {{"generate", "--seed", "1", "--out", "x"}, "--count N is required"},
      {{"generate", "--count", "2"}, "--out DIR is required"},
      {{"generate", "--count", "0", "--out", "x"}, "out of range"},
      {{"generate", "--count", "two", "--out", "x"}, "not an integer"},
      {{"generate", "--seed", "-1", "--count", "1", "--out", "x"}, "out of range"},
      {{"generate", "--count", "1", "--out", ""}, "empty directory name"},
      {{"generate", "--count", "1", "--out", "x", "--speed", "nan"}, "not a finite number"},
      {{"generate", "--count", "1", "--out", "x", "--colour", "red"}, "unknown argument '--colour'"},
      {{"generate", "--seed", "1999999999", "--count", "5", "--out", "x"}, "exceeds"},
  };
  for (const auto& c : cases) {
    try {
      (void)apps::parseWorldsArgs(c.args);
      ADD_FAILURE() << "accepted: " << (c.args.empty() ? "" : c.args[0]);
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  const apps::WorldsArgs ok = apps::parseWorldsArgs({"generate", "--seed", "1000", "--count", "30", "--out", "W"});
  EXPECT_EQ(ok.seed, 1000u);
  EXPECT_EQ(ok.count, 30);
  EXPECT_EQ(ok.out_dir, "W");
}

TEST(MissionTags, ListOfWordsIsReadAndAnythingElseIsRefused) {
  const fs::path dir = generate("gen_tags", 3, 1);
  const fs::path mission = dir / "world_0003.mission.yaml";
  const apps::Mission m = apps::loadMission(mission, {});
  EXPECT_FALSE(m.tags.empty());
  EXPECT_EQ(apps::loadMission(mission, {"tags=[a, b-2, c.d]"}).tags, (std::vector<std::string>{"a", "b-2", "c.d"}));
  EXPECT_EQ(apps::loadMission(mission, {"tags=solo"}).tags, (std::vector<std::string>{"solo"}));
  for (const char* bad : {"tags=[a b]", "tags=[[x]]", "tags={k: v}", "tags=[\"\"]"}) {
    EXPECT_THROW((void)apps::loadMission(mission, {bad}), core::ConfigError) << bad;
  }
}

}  // namespace
}  // namespace aerobat::worlds
