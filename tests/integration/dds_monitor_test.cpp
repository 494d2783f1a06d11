// `aerobat monitor` against real `aerobat run --clock realtime` processes over Cyclone DDS on
// `lo`: every topic at >= 80 % of its nominal rate, injected planning overruns on the events
// topic with the counts of summary.json, and Ctrl-C stopping a realtime run cleanly. Each test
// uses its own DDS domain (from the pid) so parallel tests never cross-talk; nothing asserts a
// wall-clock limit, only counts and rates with margins.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "integration_support.hpp"

namespace {

using aerobat::apps::test::sourceDir;
using aerobat::apps::test::hallway;
using aerobat::apps::test::readFile;

namespace fs = std::filesystem;
using aerobat::apps::test::Child;
using aerobat::apps::test::spawn;
using aerobat::apps::test::waitExit;
using aerobat::apps::test::waitForText;
using Clock = std::chrono::steady_clock;

/// A unique-enough DDS domain for this test process (1..230; `salt` separates tests).
int testDomain(int salt) { return 1 + static_cast<int>((getpid() * 7 + salt) % 230); }

/// The number after `"key":` following the first `"scope":` in `json` (NaN when absent).
double numberIn(const std::string& json, const std::string& scope, const std::string& key) {
  auto pos = json.find("\"" + scope + "\":");
  if (pos == std::string::npos) return std::nan("");
  pos = json.find("\"" + key + "\":", pos);
  if (pos == std::string::npos) return std::nan("");
  try {
    return std::stod(json.substr(pos + key.size() + 3));
  } catch (const std::exception&) {
    return std::nan("");  // null
  }
}
/// The part of `json` after `"tasks":{` (where task names are keys).
std::string tasksPart(const std::string& json) {
  const auto pos = json.find("\"tasks\":{");
  return pos == std::string::npos ? std::string() : json.substr(pos);
}
std::string lastLine(const std::string& text) {
  const auto end = text.find_last_not_of('\n');
  if (end == std::string::npos) return {};
  const auto start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / (name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Start a monitor on `domain` and wait until it is up (its first refresh line).
Child startMonitor(int domain, const fs::path& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"monitor", "--domain", std::to_string(domain), "--json", "--duration", "300"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child m = spawn(args, dir, "monitor");
  EXPECT_GT(m.pid, 0);
  EXPECT_TRUE(waitForText(m, "\"type\":\"refresh\"", std::chrono::seconds(60))) << readFile(m.err);
  return m;
}

/// Stop the monitor (Ctrl-C) after the run ended and return its summary line.
std::string stopMonitor(Child& m) {
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // what is in flight arrives
  kill(m.pid, SIGINT);
  EXPECT_EQ(waitExit(m, std::chrono::seconds(60)), 0) << readFile(m.err);
  const std::string summary = lastLine(readFile(m.out));
  EXPECT_NE(summary.find("\"type\":\"summary\""), std::string::npos) << summary;
  return summary;
}

TEST(DdsMonitor, SeesEveryTopicAtItsNominalRateFromARealtimeRun) {
  const fs::path dir = freshDir("dds_monitor_rates");
  const int domain = testDomain(1);
  const fs::path trace = dir / "trace.csv";
  Child mon = startMonitor(domain, dir, {"--trace", trace.string()});
  Child run = spawn({"run", hallway(), "--clock", "realtime", "--quiet", "--out", (dir / "out").string(), "--set",
                     "time_limit_s=6", "--set", "dds.domain=" + std::to_string(domain)},
                    dir, "run");
  ASSERT_EQ(waitExit(run, std::chrono::seconds(180)), 0) << readFile(run.err);
  const std::string s = stopMonitor(mon);
  const std::string summary = readFile(dir / "out" / "summary.json");
  ASSERT_NE(summary.find("\"dds\":true"), std::string::npos) << summary;

  // Nominal rates (docs/dds.md, topic table): the producing task's rate for the streams, the
  // planning rate for trajectories, dds.map_hz (1) for map and frontiers, dds.task_stats_hz (2).
  const std::vector<std::pair<std::string, double>> nominal = {
      {"aerobat/state/truth", 100.0}, {"aerobat/state/estimate", 100.0}, {"aerobat/control", 100.0},
      {"aerobat/trajectory", 5.0},    {"aerobat/map", 1.0},              {"aerobat/frontiers", 1.0},
      {"aerobat/task_stats", 2.0}};
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
  // Sanitizer builds run the planner slower than its deadline (docs/benchmarks.md, timing
  // under sanitizers), so the trajectory rate is the planner's, not the telemetry's: rates are
  // asserted in the release build only.
  constexpr bool kCheckRates = false;
#else
  constexpr bool kCheckRates = true;
#endif
  for (const auto& [topic, hz] : nominal) {
    SCOPED_TRACE(topic);
    EXPECT_GE(numberIn(s, topic, "received"), 2.0) << s;
    if (kCheckRates) {
      EXPECT_GE(numberIn(s, topic, "rate_hz"), 0.8 * hz) << s;
    }
    EXPECT_EQ(numberIn(s, topic, "dropped"), 0.0) << s;
    EXPECT_GE(numberIn(s, topic, "latency_p50_us"), 0.0) << s;
  }
  // Events have no nominal rate: at least the flight's end (goal, collision or time limit).
  EXPECT_GE(numberIn(s, "aerobat/events", "received"), 1.0) << s;
  EXPECT_EQ(numberIn(s, "aerobat/events", "dropped"), 0.0) << s;
  // The state topics' deadline is known to the monitor from the writer's offered QoS.
  EXPECT_EQ(numberIn(s, "aerobat/state/truth", "deadline_ms"), 100.0) << s;
  // Task statistics made it across: the last sample equals the run's summary.
  EXPECT_EQ(numberIn(tasksPart(s), "sim", "cycles"), numberIn(tasksPart(summary), "sim", "cycles")) << s;

  // --trace: one row per received sample; each taken, published and received in that order
  // (one host's clock).
  std::ifstream in(trace);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "topic,seq,t_sample_ns,t_publish_ns,t_receive_ns");
  std::map<std::string, int> rows;
  int backwards = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string topic, seq, t_sample, t_pub, t_recv;
    ASSERT_TRUE(std::getline(row, topic, ',') && std::getline(row, seq, ',') && std::getline(row, t_sample, ',') &&
                std::getline(row, t_pub, ',') && std::getline(row, t_recv))
        << line;
    ++rows[topic];
    // A sample is published after it was taken, and received after it was published.
    backwards += std::stoll(t_pub) < std::stoll(t_sample) || std::stoll(t_recv) < std::stoll(t_pub);
  }
  EXPECT_EQ(backwards, 0);
  for (const auto& [topic, hz] : nominal) {
    EXPECT_EQ(rows[topic], numberIn(s, topic, "received")) << topic;
  }
  EXPECT_EQ(rows["aerobat/events"], numberIn(s, "aerobat/events", "received"));
}

TEST(DdsMonitor, InjectedPlanningOverrunsReachTheEventsTopicWithSummaryCounts) {
  const fs::path dir = freshDir("dds_monitor_inject");
  const int domain = testDomain(2);
  Child mon = startMonitor(domain, dir);
  Child run = spawn({"run", hallway(), "--clock", "realtime", "--quiet", "--out", (dir / "out").string(), "--set",
                     "time_limit_s=6", "--set", "dds.domain=" + std::to_string(domain), "--inject",
                     "overrun:planning:every=5:ms=300"},
                    dir, "run");
  ASSERT_EQ(waitExit(run, std::chrono::seconds(180)), 0) << readFile(run.err);
  const std::string s = stopMonitor(mon);
  const std::string summary = readFile(dir / "out" / "summary.json");
  const double misses = numberIn(tasksPart(summary), "planning", "deadline_misses");
  // The first injected cycle is planning's 5th (~1 s in): the flight went on past it.
  ASSERT_GE(misses, 1.0) << summary;
  EXPECT_GT(numberIn(summary, "flight_time_s", "flight_time_s"), 0.0);
  EXPECT_GE(numberIn(tasksPart(summary), "sim", "cycles"), 100.0) << summary;
  // Every miss is one event on the topic, and the final task statistics agree too.
  EXPECT_EQ(numberIn(s, "event_counts", "deadline_miss:planning"), misses) << s;
  EXPECT_EQ(numberIn(tasksPart(s), "planning", "deadline_misses"), misses) << s;
  EXPECT_EQ(numberIn(s, "aerobat/events", "dropped"), 0.0) << s;
  // events.jsonl holds the same misses.
  std::ifstream ev(dir / "out" / "events.jsonl");
  int in_file = 0;
  for (std::string line; std::getline(ev, line);) {
    in_file += line.find("\"kind\":\"deadline_miss\"") != std::string::npos &&
               line.find("\"task\":\"planning\"") != std::string::npos;
  }
  EXPECT_EQ(in_file, misses);
}

TEST(DdsMonitor, NothingReceivedExitsNonZero) {
  const fs::path dir = freshDir("dds_monitor_empty");
  Child mon = spawn({"monitor", "--domain", std::to_string(testDomain(3)), "--once", "--duration", "1"}, dir, "monitor");
  EXPECT_EQ(waitExit(mon, std::chrono::seconds(60)), 1);
  EXPECT_NE(readFile(mon.err).find("nothing received"), std::string::npos);
}

TEST(RunSignals, SigintStopsARealtimeRunCleanlyWithEveryOutput) {
  const fs::path dir = freshDir("run_sigint");
  const fs::path out = dir / "out";
  Child run = spawn({"run", hallway(), "--clock", "realtime", "--out", out.string(), "--set", "time_limit_s=60",
                     "--set", "dds.domain=" + std::to_string(testDomain(4))},
                    dir, "run");
  ASSERT_GT(run.pid, 0);
  // The first progress line: the tasks run and the handler is installed.
  ASSERT_TRUE(waitForText(run, "t=", std::chrono::seconds(120))) << readFile(run.out) << readFile(run.err);
  kill(run.pid, SIGINT);
  ASSERT_EQ(waitExit(run, std::chrono::seconds(120)), 128 + SIGINT) << readFile(run.err);
  for (const char* f : {"summary.json", "trajectory.csv", "timing.csv", "events.jsonl", "map.bt", "report.svg"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  EXPECT_NE(lastLine(readFile(out / "events.jsonl")).find("\"kind\":\"aborted\""), std::string::npos);
  const std::string summary = readFile(out / "summary.json");
  EXPECT_NE(summary.find("\"outcome\":\"aborted\""), std::string::npos) << summary;
  EXPECT_LT(numberIn(summary, "flight_time_s", "flight_time_s"), 60.0);
}

}  // namespace
