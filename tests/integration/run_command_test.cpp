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

TEST(RunCommand, LockstepFlightWritesEveryOutput) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "run_outputs";
  std::filesystem::remove_all(out);
  const ProcResult r = runExe("run " + hallway() + " --clock lockstep --quiet --out " + out.string() +
                              " --set time_limit_s=3");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"summary.json", "trajectory.csv", "timing.csv", "events.jsonl", "map.bt", "report.svg"}) {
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
