// The flight recorder: files appended while a run flies, whole rows only, never through a
// planted link; a real-time run killed with SIGKILL leaves parseable files that `aerobat
// summarize` turns into a summary; SIGHUP, SIGQUIT and SIGTERM stop a real-time run with
// 128 + the signal, an aborted event and every output. Margins, no wall-clock limits.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aerobat/apps/append_file.hpp"
#include "aerobat/apps/output_rows.hpp"
#include "aerobat/apps/summarize_command.hpp"
#include "aerobat/apps/text_files_sink.hpp"
#include "aerobat/core/config.hpp"
#include "child_process.hpp"
#include "integration_support.hpp"

namespace {

namespace fs = std::filesystem;
using aerobat::apps::test::Child;
using aerobat::apps::test::hallway;
using aerobat::apps::test::readFile;
using aerobat::apps::test::spawn;
using aerobat::apps::test::waitExit;
using aerobat::apps::test::waitForText;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / (name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::size_t fieldCount(const std::string& line) {
  std::size_t n = 1;
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

/// Every line of the CSV `file` has the header's field count and the file ends on '\n'.
/// Returns the rows (header left out).
std::vector<std::string> checkCsv(const fs::path& file) {
  const std::string text = readFile(file);
  EXPECT_FALSE(text.empty()) << file;
  if (text.empty()) return {};
  EXPECT_EQ(text.back(), '\n') << file;
  std::vector<std::string> lines = linesOf(text);
  const std::size_t fields = fieldCount(lines.front());
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(fieldCount(lines[i]), fields) << file << ":" << i + 1;
  lines.erase(lines.begin());
  return lines;
}

/// Every line of events.jsonl is a JSON object and the file ends on '\n' (or is empty).
std::vector<nlohmann::json> checkEvents(const fs::path& file) {
  const std::string text = readFile(file);
  std::vector<nlohmann::json> out;
  if (!text.empty()) {
    EXPECT_EQ(text.back(), '\n') << file;
  }
  for (const auto& l : linesOf(text)) {
    nlohmann::json j = nlohmann::json::parse(l, nullptr, false);
    EXPECT_TRUE(j.is_object()) << l;
    out.push_back(std::move(j));
  }
  return out;
}

aerobat::apps::TruthSample truthAt(double t_s) {
  aerobat::apps::TruthSample t;
  t.header.t_sample_ns = aerobat::core::secondsToNs(t_s);
  t.x.setConstant(t_s);
  t.u_applied.setZero();
  return t;
}

aerobat::apps::EstimateMsg estimateAt(double t_s) {
  aerobat::apps::EstimateMsg e;
  e.header.t_sample_ns = aerobat::core::secondsToNs(t_s);
  e.x.setConstant(t_s + 0.5);
  e.cov_diag.setConstant(0.25);
  return e;
}

std::string row(const aerobat::apps::TruthSample& t, const aerobat::apps::EstimateMsg* e) {
  std::ostringstream s;
  s.precision(9);
  aerobat::apps::writeTrajectoryRow(s, t, e);
  return s.str();
}

TEST(AppendFile, ReplacesASymbolicLinkPlantedAtItsNameNeverWritingThroughIt) {
  const fs::path dir = freshDir("append_link");
  const fs::path target = dir / "target.txt";
  std::ofstream(target) << "kept\n";
  fs::create_symlink(target, dir / "trajectory.csv");
  aerobat::apps::AppendFile f(dir / "trajectory.csv");
  f.append("row\n");
  f.close();
  EXPECT_EQ(readFile(target), "kept\n");
  EXPECT_FALSE(fs::is_symlink(dir / "trajectory.csv"));
  EXPECT_EQ(readFile(dir / "trajectory.csv"), "row\n");
}

TEST(TextFilesSink, WritesATrajectoryRowOnceItsEstimateIsFinal) {
  const fs::path dir = freshDir("sink_rows");
  aerobat::apps::TextFilesSink sink(dir, 1.0);
  const std::size_t header = readFile(dir / "trajectory.csv").size();
  aerobat::apps::RecordBatch b;
  b.truth = {truthAt(0.0), truthAt(0.1), truthAt(0.2)};
  b.estimates = {estimateAt(0.05)};
  sink.write(b);
  // 0.0 precedes every estimate; 0.1 and 0.2 may still get a later one before them.
  const auto e1 = estimateAt(0.05), e2 = estimateAt(0.15);
  EXPECT_EQ(readFile(dir / "trajectory.csv").substr(header), row(truthAt(0.0), nullptr));
  aerobat::apps::RecordBatch c;
  c.estimates = {e2};
  sink.write(c);
  EXPECT_EQ(readFile(dir / "trajectory.csv").substr(header), row(truthAt(0.0), nullptr) + row(truthAt(0.1), &e1));
  sink.finish();
  EXPECT_EQ(readFile(dir / "trajectory.csv").substr(header),
            row(truthAt(0.0), nullptr) + row(truthAt(0.1), &e1) + row(truthAt(0.2), &e2));
}

TEST(TextFilesSink, WritesRowsWithoutTheirEstimateOnceTheyAreOlderThanTheWait) {
  const fs::path dir = freshDir("sink_stale");
  aerobat::apps::TextFilesSink sink(dir, 1.0);
  const std::size_t header = readFile(dir / "trajectory.csv").size();
  aerobat::apps::RecordBatch b;
  b.truth = {truthAt(0.0), truthAt(0.5), truthAt(1.0)};
  sink.write(b);
  EXPECT_EQ(readFile(dir / "trajectory.csv").substr(header), row(truthAt(0.0), nullptr));
  sink.finish();
}

TEST(Summarize, RefusesAFolderThatIsNoRunsOutput) {
  const fs::path dir = freshDir("summarize_empty");
  EXPECT_THROW((void)aerobat::apps::summarizeRecording(dir), aerobat::core::ConfigError);
  EXPECT_THROW((void)aerobat::apps::summarizeRecording(dir / "absent"), aerobat::core::ConfigError);
  const auto r = aerobat::apps::test::runExeArgv({"summarize", (dir / "absent").string()});
  EXPECT_EQ(r.code, 2);
}

TEST(FlightRecorder, AKilledRealtimeRunLeavesParseableFilesThatSummarizeReads) {
  const fs::path dir = freshDir("recorder_kill");
  const fs::path out = dir / "out";
  Child run = spawn({"run", hallway(), "--clock", "realtime", "--no-dds", "--out", out.string()}, dir, "run");
  ASSERT_GT(run.pid, 0);
  ASSERT_TRUE(waitForText(run, "t=", std::chrono::seconds(120))) << readFile(run.out) << readFile(run.err);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_FALSE(run.poll()) << "the hallway flight ended before the kill";
  kill(run.pid, SIGKILL);
  ASSERT_EQ(waitExit(run, std::chrono::seconds(60)), -2);
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  const std::vector<std::string> rows = checkCsv(out / "trajectory.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_GE(std::stod(rows.back().substr(0, rows.back().find(','))), 2.0) << "at least 2 s of flight on disk";
  (void)checkCsv(out / "plans.csv");
  (void)checkEvents(out / "events.jsonl");

  const auto r = aerobat::apps::test::runExeArgv({"summarize", out.string()});
  ASSERT_EQ(r.code, 0) << r.out;
  const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(summary.at("outcome"), "incomplete");
  EXPECT_EQ(summary.at("mission"), "hallway");
  EXPECT_GE(summary.at("flight_time_s").get<double>(), 2.0);
  EXPECT_GT(summary.at("planner").at("solves").get<int>(), 0);
}

class RunSignals : public ::testing::TestWithParam<int> {};

TEST_P(RunSignals, StopARealtimeRunWithItsExitCodeAnAbortedEventAndEveryOutput) {
  const int sig = GetParam();
  const fs::path dir = freshDir("run_signal_" + std::to_string(sig));
  const fs::path out = dir / "out";
  Child run = spawn({"run", hallway(), "--clock", "realtime", "--no-dds", "--out", out.string(), "--set",
                     "time_limit_s=60"},
                    dir, "run");
  ASSERT_GT(run.pid, 0);
  ASSERT_TRUE(waitForText(run, "t=", std::chrono::seconds(120))) << readFile(run.out) << readFile(run.err);
  kill(run.pid, sig);
  ASSERT_EQ(waitExit(run, std::chrono::seconds(120)), 128 + sig) << readFile(run.err);
  for (const char* f : {"run.json", "summary.json", "trajectory.csv", "timing.csv", "events.jsonl", "plans.csv",
                        "map.bt", "report.svg"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  (void)checkCsv(out / "trajectory.csv");
  (void)checkCsv(out / "plans.csv");
  const std::vector<nlohmann::json> events = checkEvents(out / "events.jsonl");
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().at("kind"), "aborted");
  EXPECT_EQ(events.back().at("value").get<int>(), sig);
  EXPECT_EQ(nlohmann::json::parse(readFile(out / "summary.json")).at("outcome"), "aborted");
}

INSTANTIATE_TEST_SUITE_P(HupQuitTerm, RunSignals, ::testing::Values(SIGHUP, SIGQUIT, SIGTERM));

}  // namespace
