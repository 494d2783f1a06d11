// `aerobat campaign`: the settings grid, the thesis table layout, child runs with their own
// outputs, crash accounting and the bad-input contract.
#include "aerobat/apps/campaign_command.hpp"

#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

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
  // Every failed run is triaged: two seconds end on the time limit.
  EXPECT_NE(md.find("| planner.time_horizon_s=1.0 | 5 | timeout |"), std::string::npos) << md;
  EXPECT_EQ(j["cells"][0]["run_results"][0]["failure_class"].as<std::string>(), "timeout");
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

TEST(CampaignCommand, SettingsWhoseFoldersCollideAreRefusedBeforeAnyRun) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "campaign_collide";
  std::filesystem::remove_all(out);
  const ProcResult r = runExe("campaign " + hallway() + " --runs 1 --out " + out.string() +
                              " --set time_limit_s=1 --vary name=a:b,a_b");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("'name=a:b' and 'name=a_b' would share the folder 'name-a_b'"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CampaignCommand, VaryErrorsSayVaryAndNameTheWholeKey) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "campaign_vary_words";
  std::filesystem::remove_all(out);
  const ProcResult bad = runExe("campaign " + hallway() + " --runs 1 --out " + out.string() +
                                " --vary planner.horizon=time,sideways");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--vary planner.horizon: 'sideways' is not allowed"), std::string::npos) << bad.out;
  EXPECT_EQ(bad.out.find("--set"), std::string::npos) << bad.out;
  const ProcResult unknown = runExe("campaign " + hallway() + " --runs 1 --out " + out.string() + " --vary no.such.key=1,2");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("--vary no.such.key: unknown key 'no'"), std::string::npos) << unknown.out;
  // A --set error still says --set.
  const ProcResult set = runExe("campaign " + hallway() + " --runs 1 --out " + out.string() +
                                " --set sensor=sonar --vary planner.horizon=time");
  EXPECT_EQ(set.code, 2);
  EXPECT_NE(set.out.find("--set sensor: 'sonar' is not allowed"), std::string::npos) << set.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CampaignTable, AbortedRunsAreListedApartAndLeftOutOfTheSuccessRatio) {
  CampaignArgs args = twoKeyArgs();
  args.varies = {{"sensor", {"lidar"}}};
  CampaignCellResult cell;
  cell.cell = {{"sensor", "lidar"}};
  cell.runs = {fakeRun(1, true), fakeRun(2, false), fakeRun(3, true)};
  CampaignRunResult stopped = fakeRun(4, false);
  stopped.outcome = "aborted";  // stopped by Ctrl-C, summary written (as readRunSummary reads it)
  stopped.aborted = true;
  cell.runs.push_back(stopped);
  CampaignRunResult killed;  // stopped by Ctrl-C before it wrote a summary
  killed.seed = 5;
  killed.aborted = true;
  killed.failure = "exit code 130";
  cell.runs.push_back(killed);
  EXPECT_EQ(cell.successes(), 2);
  EXPECT_EQ(cell.aborted(), 2);

  const std::string md = campaignTableMarkdown(args, {cell});
  EXPECT_NE(md.find("| lidar | 2/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("2 run(s) aborted (stopped by a signal), left out of the successes / runs above"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 2 | 4 5 | "), std::string::npos) << "failed seeds, then aborted seeds: " << md;

  const YAML::Node j = YAML::Load(campaignTableJson(args, {cell}));
  const YAML::Node c = j["cells"][0];
  EXPECT_EQ(c["runs"].as<int>(), 5);
  EXPECT_EQ(c["aborted"].as<int>(), 2);
  EXPECT_EQ(c["successes"].as<int>(), 2);
  EXPECT_DOUBLE_EQ(c["success_rate"].as<double>(), 2.0 / 3.0);
  EXPECT_EQ(c["crashed"].as<int>(), 0);
  ASSERT_EQ(c["failed_seeds"].size(), 1U);
  EXPECT_EQ(c["failed_seeds"][0].as<int>(), 2);
  ASSERT_EQ(c["aborted_seeds"].size(), 2U);
  EXPECT_EQ(c["aborted_seeds"][1].as<int>(), 5);
  EXPECT_TRUE(c["run_results"][4]["aborted"].as<bool>());
  EXPECT_FALSE(c["run_results"][0]["aborted"].as<bool>());
}

TEST(CampaignRunSummary, AnAbortedOutcomeMarksTheRunAborted) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "campaign_summary_aborted";
  std::filesystem::create_directories(dir);
  const std::string rest = R"(,"success":false,"goal_distance_m":3,"flight_time_s":2,"min_clearance_m":1,)"
                           R"("estimation":{},"planner":{},"tasks":{}})";
  std::ofstream(dir / "a.json") << R"({"seed":4,"outcome":"aborted")" << rest;
  std::ofstream(dir / "t.json") << R"({"seed":5,"outcome":"timeout")" << rest;
  EXPECT_TRUE(readRunSummary(dir / "a.json").aborted);
  EXPECT_FALSE(readRunSummary(dir / "t.json").aborted);
}

// summary.json read back through nlohmann: non-finite numbers were written as null (0 here),
// integers and doubles alike are numbers; a missing or mistyped field names the file.
TEST(CampaignRunSummary, NullsAreZeroAndBadFieldsNameTheFile) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "campaign_summary_nlohmann";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.json") << R"({"seed":4,"outcome":"timeout","success":false,"goal_distance_m":null,)"
                                   R"("flight_time_s":2.0,"min_clearance_m":1,"estimation":{"position_rmse_m":null},)"
                                   R"("planner":{"solves":3,"solve_p50_ms":1.5},"tasks":{"planning":{"deadline_misses":2}}})";
  const CampaignRunResult r = readRunSummary(dir / "s.json");
  EXPECT_EQ(r.seed, 4U);
  EXPECT_EQ(r.goal_distance_m, 0.0);
  EXPECT_EQ(r.flight_time_s, 2.0);
  EXPECT_EQ(r.min_clearance_m, 1.0);
  EXPECT_EQ(r.position_rmse_m, 0.0);
  EXPECT_EQ(r.solves, 3);
  EXPECT_EQ(r.feasible, 0);
  EXPECT_EQ(r.solve_p50_ms, 1.5);
  EXPECT_EQ(r.planning_misses, 2);
  EXPECT_EQ(r.control_misses, 0);
  const auto errorOf = [](const std::filesystem::path& file) -> std::string {
    try {
      (void)readRunSummary(file);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  std::ofstream(dir / "m.json") << R"({"seed":4,"outcome":"timeout"})";
  EXPECT_EQ(errorOf(dir / "m.json"), (dir / "m.json").string() + ": missing field 'success'");
  std::ofstream(dir / "b.json") << R"({"seed":4,"outcome":7,"success":false})";
  EXPECT_EQ(errorOf(dir / "b.json").rfind((dir / "b.json").string() + ": bad field: ", 0), 0U) << errorOf(dir / "b.json");
  std::ofstream(dir / "u.json") << R"({"seed":4,)";
  EXPECT_EQ(errorOf(dir / "u.json").rfind((dir / "u.json").string() + ": unreadable: ", 0), 0U) << errorOf(dir / "u.json");
  EXPECT_EQ(errorOf(dir / "none.json"), (dir / "none.json").string() + ": not written");
}

TEST(CampaignCommand, AnInterruptedCampaignCountsItsStoppedRunsAsAbortedNotCrashed) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "campaign_interrupt";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Stands in for a run: exits 128 + SIGTERM when the campaign passes its signal on.
  const auto script = dir / "fake_run.sh";
  std::ofstream(script) << "#!/bin/sh\ntrap 'kill $!; exit 143' TERM\nsleep 60 &\necho ready\nwait $!\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  CampaignArgs a;
  a.mission = hallway();
  a.runs = 3;
  a.jobs = 1;
  a.out_dir = (dir / "out").string();
  // SIGTERM reaches this (main) thread, blocked in waitpid(), once the first run has started.
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  std::thread stopper([&] {
    pthread_sigmask(SIG_BLOCK, &term, nullptr);
    // "ready" in the run's log: its trap is installed.
    for (int i = 0; i < 6000 && readFile(dir / "out" / "runs" / "seed_1" / "run.log").find("ready") == std::string::npos;
         ++i) {
      usleep(10'000);
    }
    kill(getpid(), SIGTERM);
  });
  const int code = campaignCommand(a, script);
  stopper.join();
  EXPECT_EQ(code, 1);
  const YAML::Node j = YAML::LoadFile((dir / "out" / "table.json").string());
  const YAML::Node c = j["cells"][0];
  EXPECT_EQ(c["runs"].as<int>(), 1);  // runs never started are dropped
  EXPECT_EQ(c["aborted"].as<int>(), 1);
  EXPECT_EQ(c["crashed"].as<int>(), 0);
  EXPECT_EQ(c["failed_seeds"].size(), 0U);
  EXPECT_TRUE(c["run_results"][0]["aborted"].as<bool>());
  EXPECT_NE(c["run_results"][0]["failure"].as<std::string>().find("exit code 143"), std::string::npos);
}

TEST(CampaignCommand, SeveralMissionsOrAFolderGiveACampaignEachAndATableWithAMissionPerRow) {
  // Two missions in a folder (the shipped hallway and s_bend, paths made absolute), plus a
  // file that is not a mission, which the folder's *.mission.yaml rule leaves out.
  const auto dir = std::filesystem::path(::testing::TempDir()) / "campaign_missions_in";
  const auto out = std::filesystem::path(::testing::TempDir()) / "campaign_missions";
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(dir);
  for (const char* name : {"hallway", "s_bend"}) {
    std::string text = readFile(sourceDir() / "config" / "missions" / (std::string(name) + ".yaml"));
    for (const std::string folder : {"worlds/", "airframes/"}) {
      const std::string rel = "../" + folder, abs = (sourceDir() / "config" / folder).string();
      for (auto at = text.find(rel); at != std::string::npos; at = text.find(rel)) text.replace(at, rel.size(), abs);
    }
    std::ofstream(dir / (std::string(name) + ".mission.yaml")) << text << "tags: [" << name << ", shipped]\n";
  }
  std::ofstream(dir / "world_beside.yaml") << "image: x.pgm\n";
  const ProcResult r = runExe("campaign " + dir.string() + " --runs 1 --jobs 2 --out " + out.string() +
                              " --set time_limit_s=1 --vary planner.time_horizon_s=1.0,1.5");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::LoadFile((out / "table.json").string());
  ASSERT_EQ(j["missions"].size(), 2U) << r.out;
  EXPECT_EQ(j["missions"][0]["mission"].as<std::string>(), "hallway");
  EXPECT_EQ(j["missions"][1]["mission"].as<std::string>(), "s_bend");
  for (std::size_t m = 0; m < 2; ++m) {
    const YAML::Node settings = j["missions"][m]["settings"];
    ASSERT_EQ(settings.size(), 2U);
    // One second of flight ends on the time limit: a failure with its seed listed.
    EXPECT_EQ(settings[0]["completed"].as<int>(), 1);
    EXPECT_EQ(settings[0]["successes"].as<int>(), 0);
    EXPECT_EQ(settings[0]["outcomes"]["timeout"].as<int>(), 1);
    EXPECT_EQ(settings[1]["failed_seeds"][0].as<unsigned long>(), 1UL);
    // Each mission is a campaign of its own, with its own table.
    const auto folder = out / j["missions"][m]["folder"].as<std::string>();
    EXPECT_TRUE(std::filesystem::exists(folder / "table.json")) << folder;
  }
  const std::string md = readFile(out / "table.md");
  EXPECT_NE(md.find("| mission | tags | planner.time_horizon_s=1.0 | planner.time_horizon_s=1.5 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| s_bend | s_bend, shipped | 0/1 | 0/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| shipped | 0/2 [0.00, 65.76] % | 0/2"), std::string::npos) << md;  // by tag
  EXPECT_NE(md.find("- hallway (planner.time_horizon_s=1.5) seed 1: timeout — **timeout**"), std::string::npos) << md;
  EXPECT_NE(md.find("| timeout | 4 |"), std::string::npos) << md;  // failures by class
  EXPECT_EQ(j["missions"][0]["settings"][0]["failures"][0]["class"].as<std::string>(), "timeout");
}

TEST(CampaignCommand, AMissionGivenTwiceOrAnEmptyFolderIsRefused) {
  const ProcResult twice = runExe("campaign " + hallway() + " " + hallway() + " --runs 1 --out /tmp/never");
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.out.find("is given twice"), std::string::npos) << twice.out;
  const auto empty = std::filesystem::path(::testing::TempDir()) / "campaign_empty_folder";
  std::filesystem::create_directories(empty);
  const ProcResult none = runExe("campaign " + empty.string() + " --runs 1 --out /tmp/never");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.out.find("holds no mission"), std::string::npos) << none.out;
}

TEST(CampaignTable, TheWilsonIntervalOfASuccessRate) {
  const auto [lo, hi] = wilsonInterval(48, 50);
  EXPECT_NEAR(lo, 0.8654, 1e-3);
  EXPECT_NEAR(hi, 0.9890, 1e-3);
  const auto [lo0, hi0] = wilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 0.2775, 1e-3);
  EXPECT_EQ(wilsonInterval(0, 0), (std::pair<double, double>{0.0, 1.0}));
}

}  // namespace
}  // namespace aerobat::apps
