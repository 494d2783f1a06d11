// One generated mission flown end to end (known map, true state, lockstep): it loads, flies
// and leaves its outputs, whatever its outcome.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/run_command.hpp"
#include "aerobat/apps/worlds_command.hpp"

namespace aerobat::apps {
namespace {

namespace fs = std::filesystem;

TEST(GeneratedWorld, AShortLockstepFlightRunsAndWritesItsOutputs) {
  const char* src = std::getenv("AEROBAT_SOURCE_DIR");
  const fs::path root = src ? fs::path(src) : fs::current_path();
  const fs::path dir = fs::path(::testing::TempDir()) / "gen_flight";
  fs::remove_all(dir);
  WorldsArgs w;
  w.seed = 3;  // a room with pillars, a turn, a loop
  w.count = 1;
  w.out_dir = (dir / "worlds").string();
  w.airframe = (root / "config/airframes/edge540.yaml").string();
  ASSERT_EQ(worldsCommand(w), 0);

  RunArgs r;
  r.mission = (dir / "worlds" / "world_0003.mission.yaml").string();
  r.clock = core::ClockKind::kLockstep;
  r.seed = 1;
  r.no_dds = true;
  r.quiet = true;
  r.out_dir = (dir / "run").string();
  r.sets = {"time_limit_s=6"};
  ASSERT_EQ(runCommand(r), 0);
  for (const char* f : {"summary.json", "trajectory.csv", "events.jsonl", "plans.csv", "run.json"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
    EXPECT_GT(fs::file_size(dir / "run" / f), 0u) << f;
  }
  std::ifstream s(dir / "run" / "summary.json");
  std::stringstream ss;
  ss << s.rdbuf();
  EXPECT_NE(ss.str().find("\"mission\":\"world_0003\""), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("\"outcome\":"), std::string::npos);
  // Six seconds at ~5 m/s: the vehicle moved along the route.
  std::ifstream traj(dir / "run" / "trajectory.csv");
  std::string line;
  int rows = -1;
  while (std::getline(traj, line)) ++rows;
  EXPECT_GT(rows, 300);
}

}  // namespace
}  // namespace aerobat::apps
