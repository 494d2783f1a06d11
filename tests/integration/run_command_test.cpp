// Whole-stack runs through the `aerobat` executable and in-process: outputs, determinism and
// the bad-input contract (one-line error, non-zero exit, nothing started).
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "aerobat/apps/problem_log.hpp"

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;
using test::hallway;
using test::ProcResult;
using test::runExe;
using test::readFile;
using test::ExecOptions;
using test::ExecResult;
using test::runExeArgv;
using test::isValidUtf8;

/// A fresh, empty directory under the test temp dir.
std::filesystem::path freshDir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The arguments of a one-second lockstep hallway flight writing into `out`.
std::vector<std::string> shortFlight(const std::filesystem::path& out) {
  return {"run", hallway(), "--clock", "lockstep", "--quiet", "--no-dds", "--set", "time_limit_s=1", "--out", out.string()};
}

const char* const kOutputFiles[] = {"summary.json", "trajectory.csv", "timing.csv", "events.jsonl",
                                    "plans.csv",    "map.bt",         "report.svg", "run.json",
                                    "flight.mcap"};


TEST(RunCommand, LockstepFlightWritesEveryOutput) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "run_outputs";
  std::filesystem::remove_all(out);
  const ProcResult r = runExe("run " + hallway() + " --clock lockstep --quiet --out " + out.string() +
                              " --set time_limit_s=3");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"summary.json", "trajectory.csv", "timing.csv", "events.jsonl", "map.bt", "report.svg",
                        "flight.mcap"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
    EXPECT_GT(std::filesystem::file_size(out / f), 0u) << f;
  }
  const std::string summary = readFile(out / "summary.json");
  for (const char* key : {"\"mission\":\"hallway\"", "\"clock\":\"lockstep\"", "\"outcome\":", "\"success\":",
                          "\"goal_distance_m\":", "\"flight_time_s\":", "\"min_clearance_m\":", "\"estimation\":",
                          "\"planner\":", "\"tasks\":", "\"sim\":", "\"control\":", "\"deadline_misses\":"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << " in " << summary;
  }
  // One row per 100 Hz sim step from t = 0 to the flight's end (goal, collision or limit).
  const auto pos = summary.find("\"flight_time_s\":");
  ASSERT_NE(pos, std::string::npos);
  const double flight_s = std::stod(summary.substr(pos + 16));
  EXPECT_GT(flight_s, 0.5);
  EXPECT_LE(flight_s, 3.0 + 1e-9);
  const std::string csv = readFile(out / "trajectory.csv");
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;  // minus the header
  EXPECT_EQ(rows, std::lround(flight_s * 100.0) + 1);
}

// The perception and estimation figures (issue #17) of a run on S-UKF-LG with the visibility
// cost, and the problems it records.
TEST(RunCommand, PerceptionFiguresAndRecordedProblemsOfAUkfRunWithTheCost) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "run_perception";
  std::filesystem::remove_all(out);
  const auto problems = std::filesystem::path(::testing::TempDir()) / "run_perception_problems.jsonl";
  const ProcResult r = runExe("run " + hallway() + " --clock lockstep --quiet --no-dds --out " + out.string() +
                              " --record-problems " + problems.string() +
                              " --set time_limit_s=3 --set estimator=ukf --set planner.visibility_cost=1");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node s = YAML::LoadFile((out / "summary.json").string());
  // 30 Hz camera over 3 s, each frame with tracked features well inside the cone.
  EXPECT_GE(s["perception"]["frames"].as<int>(), 80);
  EXPECT_GT(s["perception"]["features_tracked_mean"].as<double>(), 50.0);
  EXPECT_GT(s["perception"]["visibility_mean"].as<double>(), 5.0);
  EXPECT_LT(s["perception"]["visibility_mean"].as<double>(), s["perception"]["features_tracked_mean"].as<double>());
  const YAML::Node e = s["estimation"];
  EXPECT_GT(e["position_cov_trace_mean_m2"].as<double>(), 0.0);
  EXPECT_GT(e["position_cov_trace_final_m2"].as<double>(), 0.0);
  EXPECT_GT(e["nees_position_per_dof"].as<double>(), 0.0);
  EXPECT_GT(e["nees_attitude_per_dof"].as<double>(), 0.0);
  EXPECT_GT(e["position_error_mean_m"].as<double>(), 0.0);
  EXPECT_LE(e["position_error_mean_m"].as<double>(), e["position_rmse_m"].as<double>() + 1e-12);
  EXPECT_GT(s["planner"]["plan_visibility_mean"].as<double>(), 0.0);
  // trajectory.csv and plans.csv carry the new columns; the plans say what the cost did.
  const std::string traj = readFile(out / "trajectory.csv");
  EXPECT_NE(traj.substr(0, traj.find('\n')).find(",visibility,features_tracked"), std::string::npos);
  std::istringstream plans(readFile(out / "plans.csv"));
  std::string header, row;
  std::getline(plans, header);
  EXPECT_NE(header.find("features,visibility_first_feasible,visibility,visibility_iterations,recovery,exit_heading,"
                        "map_age_s"),
            std::string::npos);
  int with_features = 0;
  while (std::getline(plans, row)) {
    std::vector<std::string> f;
    std::stringstream ss(row);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    // Counted from the end (the failure column may hold quoted commas): features,
    // visibility_first_feasible, visibility, visibility_iterations, recovery, exit_heading
    // (may be empty), map_age_s.
    ASSERT_GE(f.size(), 7u);
    EXPECT_GE(std::stod(f.back()), 0.0) << row;
    EXPECT_LT(std::stod(f.back()), 0.3) << "a map update is never that late without a fault: " << row;
    if (std::stoi(f[f.size() - 7]) == 0) continue;
    ++with_features;
    EXPECT_GE(std::stod(f[f.size() - 5]), std::stod(f[f.size() - 6])) << "the plan is never less visible: " << row;
    EXPECT_TRUE(f[f.size() - 3] == "0" || f[f.size() - 3] == "1") << row;
  }
  EXPECT_GT(with_features, 5);
  const ProblemLog log = readProblemLog(problems);
  EXPECT_GT(log.problems.size(), 5u);
  EXPECT_EQ(log.sets.size(), 3u);
}

TEST(RunCommand, LockstepIsBitIdenticalForOneSeed) {
  const Mission m = loadMission(hallway(), {"time_limit_s=2"}, 11);
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  FlightLog a, b;
  (void)flyMission(m, args, &a);
  (void)flyMission(m, args, &b);
  ASSERT_EQ(a.truth.size(), b.truth.size());
  ASSERT_GT(a.truth.size(), 100u);
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    ASSERT_EQ(a.truth[i].header.t_sample_ns, b.truth[i].header.t_sample_ns);
    ASSERT_TRUE(a.truth[i].x == b.truth[i].x) << "sample " << i;
  }
  const Mission m2 = loadMission(hallway(), {"time_limit_s=2"}, 12);
  FlightLog c;
  (void)flyMission(m2, args, &c);
  EXPECT_FALSE(c.truth.front().x == a.truth.front().x) << "another seed perturbs the start differently";
}

TEST(RunCommand, BadInputFailsBeforeAnythingStarts) {
  const std::string m = hallway();
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"run " + m + " --set planner.horizn=time", "--set planner.horizn: unknown key"},
      {"run " + m + " --set sensor=sonar", "--set sensor: 'sonar' is not allowed (allowed: lidar, stereo)"},
      {"run " + m + " --set time_limit_s=abc", "--set time_limit_s: 'abc' is not a number"},
      {"run " + m + " --set world=/nonexistent/w.yaml", "/nonexistent/w.yaml: file not found"},
      {"run /nonexistent/mission.yaml", "/nonexistent/mission.yaml: file not found"},
      {"run " + m + " --inject overrun:planning:5:100", "expected every=K as the third field"},
      {"run " + m + " --inject overrun:nosuchtask:every=5:ms=100", "--inject: unknown task 'nosuchtask'"},
      {"run " + m + " --clock sometimes", "--clock: 'sometimes' is not allowed"},
      {"run " + m + " --set 'dds.interface=lo\"/>'", "--set dds.interface: 'lo\"/>' is not an interface name or address"},
      {"monitor --interface 'eth 0'", "--interface: 'eth 0' is not an interface name or address"},
      {"frobnicate", "unknown command 'frobnicate'"},
  };
  for (const auto& c : cases) {
    const ProcResult r = runExe(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    EXPECT_EQ(r.out.find("flying"), std::string::npos) << "nothing may start: " << r.out;
  }
}

TEST(RunCommand, EmptyValuesAndUnknownDottedKeysAreRefusedBeforeTheFlight) {
  const std::string m = hallway() + " --clock lockstep --set time_limit_s=1";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"run " + m + " --out ''", "--out: empty directory name"},
      {"run " + m + " --set sensor= --set estimator=", "--set 'sensor=': empty value for sensor"},
      {"run " + m + " --set no.such.key=1", "--set no.such.key: unknown key 'no'"},
  };
  for (const auto& c : cases) {
    const ProcResult r = runExe(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.find("hallway.yaml: no"), std::string::npos) << "the file is not to blame: " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    EXPECT_EQ(r.out.find("flying"), std::string::npos) << "nothing may start: " << r.out;
  }
}

TEST(RunCommand, AnOutDirThatCannotBeWrittenIsRefusedBeforeTheFlight) {
  const auto dir = freshDir("bad_out");
  std::ofstream(dir / "a_file") << "not a directory\n";
  for (const std::string& out : {std::string("/proc/aerobat_no_such_dir"), (dir / "a_file").string(),
                                (dir / "a_file" / "below").string()}) {
    const ProcResult r = runExe("run " + hallway() + " --clock lockstep --set time_limit_s=1 --no-dds --out " + out);
    EXPECT_EQ(r.code, 2) << out << "\n" << r.out;
    EXPECT_NE(r.out.find("--out " + out), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    EXPECT_EQ(r.out.find("flying"), std::string::npos) << "nothing may start: " << r.out;
  }
}

TEST(RunCommand, AWorldWithAHugePgmIsRefusedWithExit2NamingTheFileAtASmallPeakRss) {
  const auto dir = freshDir("huge_world");
  struct Case {
    std::string name, bytes;
  };
  const Case cases[] = {{"huge.pgm", "P5\n100000 100000\n255\n"},
                        {"short.pgm", "P5\n20000 20000\n255\n" + std::string(100, '\x7f')}};
  for (const auto& c : cases) {
    std::ofstream(dir / c.name, std::ios::binary) << c.bytes;
    const auto world = dir / (c.name + ".yaml");
    std::ofstream(world) << "image: " << c.name << "\nresolution: 0.1\norigin: [0, 0, 0]\nwall_height: 3\n";
    const ExecResult r = runExeArgv({"run", hallway(), "--clock", "lockstep", "--no-dds", "--set", "world=" + world.string()});
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find((dir / c.name).string()), std::string::npos) << r.out;
    EXPECT_LT(r.max_rss_kib, 400 * 1024) << "peak RSS of the refused run, KiB";
  }
}

TEST(RunCommand, QuietPrintsNothingForACleanRun) {
  const auto out = freshDir("quiet_run");
  const ExecResult r = runExeArgv(shortFlight(out));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "");
}

TEST(RunCommand, SymlinksPlantedInOutAreReplacedNeverWrittenThrough) {
  const auto out = freshDir("planted_out");
  const auto victims = freshDir("planted_victims");
  for (const char* f : kOutputFiles) {
    std::ofstream(victims / f) << "precious\n";
    std::filesystem::create_symlink(victims / f, out / f);
  }
  const ExecResult r = runExeArgv(shortFlight(out));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : kOutputFiles) {
    EXPECT_TRUE(readFile(victims / f) == "precious\n") << f << " was written through its link";
    EXPECT_FALSE(std::filesystem::is_symlink(out / f)) << f;
    EXPECT_GT(std::filesystem::file_size(out / f), 0u) << f;
  }
}

TEST(RunCommand, AWriteThatFailsLeavesNoPartialRow) {
  const auto out = freshDir("failed_write");
  // 64 KiB per file: summary.json fits, two seconds of trajectory.csv do not. In real time the
  // recorder writes a batch every 50 ms of wall time, so the first batches fit before the
  // limit; in lockstep the whole flight takes a few batches, each larger than the limit, and
  // whether any row lands first depends on the machine's speed.
  std::vector<std::string> args = shortFlight(out);
  args[3] = "realtime";
  args[7] = "time_limit_s=2";
  const ExecResult r = runExeArgv(args, ExecOptions{64 * 1024});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("trajectory.csv"), std::string::npos) << r.out;
  // The streamed file keeps the whole rows written before the failure, and only those.
  const std::string trajectory = readFile(out / "trajectory.csv");
  ASSERT_FALSE(trajectory.empty());
  EXPECT_EQ(trajectory.back(), '\n') << "trajectory.csv ends in a partial row";
  const auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ','); };
  std::istringstream lines(trajectory);
  std::string header, line;
  std::getline(lines, header);
  std::size_t rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(fields(line), fields(header)) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 0u);
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(std::find(std::begin(kOutputFiles), std::end(kOutputFiles), name), std::end(kOutputFiles))
        << "left behind: " << name;
    // flight.mcap may end in a cut chunk: streaming readers stop at the last whole one
    // (McapNodeReader.AccountsForEveryMessageOfAFlight reads a killed run's file).
    if (name != "flight.mcap") {
      EXPECT_LT(e.file_size(), 64u * 1024u) << name << " stops at the write limit";
    }
  }
}

TEST(RunCommand, ControlCharactersAndInvalidUtf8InTheMissionNameKeepOutputsWellFormed) {
  const auto out = freshDir("odd_name");
  std::vector<std::string> args = shortFlight(out);
  args.push_back("--set");
  args.push_back("name=\"a\\u0001b <&'\\\"> \xff\xfe end\"");
  const ExecResult r = runExeArgv(args);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string json = readFile(out / "summary.json");
  EXPECT_TRUE(isValidUtf8(json)) << json;
  EXPECT_EQ(std::count_if(json.begin(), json.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }), 1)
      << "raw control characters besides the final newline: " << json.substr(0, 80);
  EXPECT_NE(json.find("\"mission\":\"a\\u0001b <&'\\\"> \xEF\xBF\xBD\xEF\xBF\xBD end\""), std::string::npos) << json.substr(0, 120);
  const std::string svg = readFile(out / "report.svg");
  EXPECT_TRUE(isValidUtf8(svg));
  EXPECT_FALSE(test::hasXmlForbiddenChar(svg));
  EXPECT_NE(svg.find("aerobat — a\xEF\xBF\xBD" "b &lt;&amp;&apos;&quot;&gt; \xEF\xBF\xBD\xEF\xBF\xBD end"), std::string::npos);
}

TEST(RunCommand, MalformedMissionYamlNamesFileAndLine) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "bad_mission";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "m.yaml") << "name: bad\nworld: [unclosed\n";
  const ProcResult r = runExe("run " + (dir / "m.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("m.yaml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("malformed YAML"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace aerobat::apps
