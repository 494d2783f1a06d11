// `aerobat campaign`: the settings grid, the thesis table layout, child runs with their own
// outputs, crash accounting and the bad-input contract.
#include "aerobat/apps/campaign_command.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "aerobat/core/config.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;
using test::hallway;
using test::ProcResult;
using test::runExe;
using test::readFile;

CampaignArgs twoKeyArgs() {
  CampaignArgs a;
  a.mission = "m.yaml";
  a.runs = 3;
  a.out_dir = "unused";
  a.varies = {{"sensor", {"lidar", "stereo"}}, {"planner.horizon", {"time", "frontier_midpoint"}}};
  return a;
}

CampaignRunResult fakeRun(unsigned long seed, bool success) {
  CampaignRunResult r;
  r.seed = seed;
  r.completed = true;
  r.success = success;
  r.outcome = success ? "reached" : "collided";
  r.flight_time_s = 10.0;
  r.wall_s = 1.0;
  return r;
}

TEST(CampaignCells, CartesianProductWithTheFirstKeySlowest) {
  const auto cells = campaignCells(twoKeyArgs());
  ASSERT_EQ(cells.size(), 4U);
  EXPECT_EQ(cells[0], (CampaignCell{{"sensor", "lidar"}, {"planner.horizon", "time"}}));
  EXPECT_EQ(cells[1], (CampaignCell{{"sensor", "lidar"}, {"planner.horizon", "frontier_midpoint"}}));
  EXPECT_EQ(cells[3], (CampaignCell{{"sensor", "stereo"}, {"planner.horizon", "frontier_midpoint"}}));
  EXPECT_EQ(cellFolderName(cells[1]), "sensor-lidar__planner.horizon-frontier_midpoint");
  CampaignArgs none = twoKeyArgs();
  none.varies.clear();
  ASSERT_EQ(campaignCells(none).size(), 1U);
  EXPECT_EQ(cellFolderName(campaignCells(none)[0]), "runs");
  EXPECT_EQ(cellFolderName({{"planner.prediction_s", "0.05"}, {"note", "a b/c"}}), "planner.prediction_s-0.05__note-a_b_c");
}

TEST(CampaignTable, TwoVariedKeysGiveTheThesisLayout) {
  const CampaignArgs args = twoKeyArgs();
  std::vector<CampaignCellResult> cells;
  const bool outcomes[4][3] = {{true, false, true}, {true, true, true}, {false, false, true}, {true, true, false}};
  const auto grid = campaignCells(args);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    CampaignCellResult cell;
    cell.cell = grid[c];
    for (unsigned long s = 0; s < 3; ++s) cell.runs.push_back(fakeRun(1 + s, outcomes[c][s]));
    cells.push_back(cell);
  }
  CampaignRunResult crashed;
  crashed.seed = 4;
  crashed.failure = "killed by signal Segmentation fault";
  cells[3].runs.push_back(crashed);

  const std::string md = campaignTableMarkdown(args, cells);
  EXPECT_NE(md.find("| sensor \\ planner.horizon | time | frontier_midpoint |"), std::string::npos) << md;
  EXPECT_NE(md.find("| lidar | 2/3 | 3/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| stereo | 1/3 | 2/4 |"), std::string::npos) << md;
  // Failed seeds are listed per setting: collided seed 3 and the crashed seed 4 on the last cell.
  EXPECT_NE(md.find("| 3 4 |"), std::string::npos) << md;

  const YAML::Node j = YAML::Load(campaignTableJson(args, cells));
  ASSERT_EQ(j["cells"].size(), 4U);
  EXPECT_EQ(j["cells"][0]["settings"]["sensor"].as<std::string>(), "lidar");
  EXPECT_EQ(j["cells"][0]["successes"].as<int>(), 2);
  EXPECT_EQ(j["cells"][3]["runs"].as<int>(), 4);
  EXPECT_EQ(j["cells"][3]["completed"].as<int>(), 3);
  EXPECT_EQ(j["cells"][3]["crashed"].as<int>(), 1);
  EXPECT_EQ(j["cells"][3]["outcomes"]["collided"].as<int>(), 1);
  EXPECT_EQ(j["cells"][3]["run_results"][3]["failure"].as<std::string>(), crashed.failure);
}

TEST(CampaignCommand, RunsEveryCellAsChildProcessesAndTabulatesThem) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "campaign_grid";
  std::filesystem::remove_all(out);
  const ProcResult r = runExe("campaign " + hallway() + " --runs 2 --jobs 2 --seed 5 --out " + out.string() +
                              " --set time_limit_s=2 --vary planner.time_horizon_s=1.0,1.5");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::LoadFile((out / "table.json").string());
  ASSERT_EQ(j["cells"].size(), 2U);
  for (std::size_t c = 0; c < 2; ++c) {
    const YAML::Node cell = j["cells"][c];
    EXPECT_EQ(cell["runs"].as<int>(), 2);
    EXPECT_EQ(cell["completed"].as<int>(), 2);
    // Two seconds of a hallway flight end on the time limit.
    EXPECT_EQ(cell["outcomes"]["timeout"].as<int>(), 2) << r.out;
    for (unsigned long seed : {5UL, 6UL}) {
      const auto dir = out / cell["folder"].as<std::string>() / ("seed_" + std::to_string(seed));
      const YAML::Node s = YAML::LoadFile((dir / "summary.json").string());
      EXPECT_EQ(s["seed"].as<unsigned long>(), seed);
      EXPECT_EQ(s["clock"].as<std::string>(), "lockstep");
      EXPECT_TRUE(std::filesystem::exists(dir / "report.svg"));
      EXPECT_TRUE(std::filesystem::exists(dir / "run.log"));
    }
  }
  EXPECT_EQ(j["cells"][1]["settings"]["planner.time_horizon_s"].as<std::string>(), "1.5");
  const std::string md = readFile(out / "table.md");
  EXPECT_NE(md.find("| planner.time_horizon_s | successes / runs |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1.0 | 0/2 |"), std::string::npos) << md;
  EXPECT_NE(r.out.find("[   4/4]"), std::string::npos) << r.out;  // one progress line per run
}

TEST(CampaignCommand, ARunThatFailsIsCountedAndTheExitCodeSaysSo) {
  CampaignArgs a;
  a.mission = hallway();
  a.runs = 2;
  a.jobs = 2;
  a.out_dir = (std::filesystem::path(::testing::TempDir()) / "campaign_crash").string();
  std::filesystem::remove_all(a.out_dir);
  // /bin/false stands in for a run that dies: exit status 1, no summary.json.
  EXPECT_EQ(campaignCommand(a, "/bin/false"), 1);
  const YAML::Node j = YAML::LoadFile((std::filesystem::path(a.out_dir) / "table.json").string());
  ASSERT_EQ(j["cells"].size(), 1U);
  EXPECT_EQ(j["cells"][0]["crashed"].as<int>(), 2);
  EXPECT_EQ(j["cells"][0]["successes"].as<int>(), 0);
  EXPECT_NE(j["cells"][0]["run_results"][0]["failure"].as<std::string>().find("exit code 1"), std::string::npos);
}

TEST(CampaignCommand, BadVaryValueFailsBeforeAnyRunStarts) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "campaign_bad";
  std::filesystem::remove_all(out);
  const ProcResult r = runExe("campaign " + hallway() + " --runs 2 --out " + out.string() +
                              " --vary planner.horizon=time,sideways");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("planner.horizon"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sideways"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));

  const ProcResult unknown = runExe("campaign " + hallway() + " --runs 1 --out " + out.string() + " --vary plannr.rate_hz=5");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("plannr"), std::string::npos) << unknown.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace aerobat::apps
