// `aerobat campaign --backend slurm` without a cluster: parsing Slurm's output, the batch
// script and its records, how each way a task can end is judged, absolute paths, the flags.
// The same against a real single-node cluster: tests/cluster/.
#include "aerobat/apps/campaign_slurm.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/slurm_client.hpp"
#include "aerobat/core/config.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::readFile;

std::filesystem::path freshDir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string errorOf(const std::vector<std::string>& args) {
  try {
    (void)parseCampaignArgs(args);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

/// A summary.json of the DESIGN.md §5 schema with `outcome`.
void writeSummary(const std::filesystem::path& dir, unsigned long seed, const std::string& outcome) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "summary.json") << R"({"seed":)" << seed << R"(,"outcome":")" << outcome << R"(","success":)"
                                      << (outcome == "reached" ? "true" : "false")
                                      << R"(,"goal_distance_m":0.4,"flight_time_s":6.5,"min_clearance_m":1,)"
                                         R"("estimation":{},"planner":{},"tasks":{}})";
}

TEST(SlurmClient, ParsesSqueueRowsOfArrayTasks) {
  const SlurmTaskStates s = parseSqueue("12|0|RUNNING\n12|1|PENDING\n13|N/A|RUNNING\n12|2|COMPLETED\n\n");
  ASSERT_EQ(s.size(), 3U);
  EXPECT_EQ(s.at("12_0"), "RUNNING");
  EXPECT_EQ(s.at("12_1"), "PENDING");
  EXPECT_EQ(s.at("12_2"), "COMPLETED");
}

TEST(SlurmClient, ParsesSacctFinalStatesAndSkipsPendingRanges) {
  const SlurmTaskStates s = parseSacct("20_0|COMPLETED\n20_1|CANCELLED by 0\n20_[2-5]|PENDING\n21|FAILED\n");
  ASSERT_EQ(s.size(), 2U);
  EXPECT_EQ(s.at("20_0"), "COMPLETED");
  EXPECT_EQ(s.at("20_1"), "CANCELLED");
}

TEST(SlurmClient, ReadsMaxArraySizeAccountingAndKillWait) {
  const SlurmConfig c = parseSlurmConfig(
      "Configuration data as of 2026-01-01T00:00:00\nAccountingStorageType   = accounting_storage/slurmdbd\n"
      "KillWait                = 5 sec\nMaxArraySize            = 4\n");
  EXPECT_EQ(c.max_array_size, 4);
  EXPECT_EQ(c.kill_wait_s, 5);
  EXPECT_TRUE(c.accounting);
  EXPECT_FALSE(parseSlurmConfig("AccountingStorageType = accounting_storage/none\n").accounting);
  EXPECT_EQ(parseSlurmConfig("").max_array_size, 1001);  // Slurm's default
}

TEST(SlurmClient, StatesArePendingRunningOrFinal) {
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL", "PREEMPTED"}) {
    EXPECT_TRUE(isFinalSlurmState(s)) << s;
  }
  for (const char* s : {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "REQUEUED"}) EXPECT_FALSE(isFinalSlurmState(s)) << s;
  EXPECT_TRUE(isPendingSlurmState("PENDING"));
  EXPECT_TRUE(isPendingSlurmState("REQUEUED"));
  EXPECT_FALSE(isPendingSlurmState("RUNNING"));
}

TEST(SlurmClient, ShellWordsComeBackWordForWordThroughBash) {
  const std::vector<std::string> words = {"plain/path-1.yaml", "", "two words", "it's", "back\\slash", "$HOME `x` \"q\"",
                                          "goal.position=[30,12,1.5]", "new\nline\ttab", "ü ctrl\x01", "*;|&"};
  const auto dir = freshDir("slurm_shell_words");
  std::string line;
  for (const auto& w : words) {
    EXPECT_EQ(shellWord(w).find('\n'), std::string::npos) << w;
    line += (line.empty() ? "" : " ") + shellWord(w);
  }
  std::ofstream(dir / "line") << line << "\n";
  // Every word back, NUL-terminated, as the batch script's `eval "set -- $line"` sees them.
  const std::string cmd = "bash -c 'eval \"set -- $(cat " + (dir / "line").string() + ")\"; printf \"%s\\0\" \"$@\"' > " +
                          (dir / "words").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string got = readFile(dir / "words");
  std::vector<std::string> back;
  std::string cur;
  for (const char c : got) {
    if (c == '\0') {
      back.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  EXPECT_EQ(back, words);
  EXPECT_EQ(shellWord("a.yaml"), "a.yaml");
}

TEST(SlurmTask, TheBatchScriptRunsItsLineAndWritesTheEndRecord) {
  const auto dir = freshDir("slurm_task_script");
  std::ofstream(dir / "run_task.sh") << slurmTaskScript();
  const auto run = dir / "run one";
  std::filesystem::create_directories(run);
  writeSummary(run, 1, "aborted");  // left by an earlier attempt
  std::ofstream(dir / "runs.txt") << slurmRunListLine(dir / "unused", {"/bin/true"}) << "\n"
                                  << slurmRunListLine(run, {"/bin/sh", "-c", "echo 'flew it'; exit 3"}) << "\n";
  // Task 0 of the array submitted at offset 1: the second line.
  const std::string cmd = "cd " + dir.string() + " && SLURM_ARRAY_TASK_ID=0 bash run_task.sh runs.txt 1 > task.out 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_EQ(readFile(run / "run.log"), "flew it\n");
  EXPECT_FALSE(std::filesystem::exists(run / "summary.json"));
  SlurmTaskEvidence e;
  readSlurmTaskLog(dir / "task.out", e);
  EXPECT_TRUE(e.started);
  ASSERT_TRUE(e.exit_code.has_value()) << readFile(dir / "task.out");
  EXPECT_EQ(*e.exit_code, 3);
  EXPECT_GT(e.wall_s, 0.0);
  EXPECT_LT(e.wall_s, 60.0);
  EXPECT_NE(readFile(dir / "task.out").find("aerobat-task: start line=2"), std::string::npos);
}

TEST(SlurmTask, TheLogGivesSlurmsNoteWhenItKilledTheTask) {
  const auto dir = freshDir("slurm_task_log");
  std::ofstream(dir / "t.out") << "aerobat-task: start line=1 host=n1 dir=/x\n"
                               << "slurmstepd-n1: error: *** JOB 6 ON n1 CANCELLED AT 2026-12-24T10:50:16 DUE TO TIME "
                                  "LIMIT ***\naerobat-task: signalled\naerobat-task: end exit=143 wall_ns=61000000000\n";
  SlurmTaskEvidence e;
  readSlurmTaskLog(dir / "t.out", e);
  EXPECT_EQ(*e.exit_code, 143);
  EXPECT_DOUBLE_EQ(e.wall_s, 61.0);
  EXPECT_NE(e.stepd_note.find("DUE TO TIME LIMIT"), std::string::npos);
  SlurmTaskEvidence none;
  readSlurmTaskLog(dir / "missing.out", none);
  EXPECT_FALSE(none.started);
}

SlurmTaskEvidence evidence(const std::string& state, bool started, std::optional<int> exit_code,
                           const std::string& note = "") {
  SlurmTaskEvidence e;
  e.state = state;
  e.started = started;
  e.exit_code = exit_code;
  e.wall_s = 2.5;
  e.stepd_note = note;
  return e;
}

TEST(SlurmTask, WaitingAndRunningTasksAreNotJudgedYet) {
  const auto dir = freshDir("slurm_judge_wait");
  EXPECT_EQ(judgeSlurmTask(evidence("PENDING", false, {}), dir, false).verdict, SlurmTaskVerdict::kPending);
  EXPECT_EQ(judgeSlurmTask(evidence("REQUEUED", true, {}), dir, false).verdict, SlurmTaskVerdict::kPending);
  EXPECT_EQ(judgeSlurmTask(evidence("RUNNING", true, {}), dir, false).verdict, SlurmTaskVerdict::kRunning);
  EXPECT_EQ(judgeSlurmTask(evidence("COMPLETING", true, 0), dir, false).verdict, SlurmTaskVerdict::kRunning);
}

TEST(SlurmTask, ACompletedTaskIsItsRunsSummary) {
  const auto dir = freshDir("slurm_judge_done");
  writeSummary(dir, 7, "reached");
  const SlurmTaskJudgement j = judgeSlurmTask(evidence("COMPLETED", true, 0), dir, false);
  ASSERT_EQ(j.verdict, SlurmTaskVerdict::kEnded);
  EXPECT_TRUE(j.result.completed);
  EXPECT_TRUE(j.result.success);
  EXPECT_FALSE(j.result.aborted);
  EXPECT_DOUBLE_EQ(j.result.wall_s, 2.5);
  // The same when Slurm no longer knows the task: its end record says how it ended.
  EXPECT_TRUE(judgeSlurmTask(evidence("", true, 0), dir, false).result.completed);
  // A run that exited 1 failed, whatever its folder holds.
  const SlurmTaskJudgement failed = judgeSlurmTask(evidence("FAILED", true, 1), dir, false);
  EXPECT_FALSE(failed.result.completed);
  EXPECT_FALSE(failed.result.aborted);
  EXPECT_EQ(failed.result.failure, "exit code 1");
}

TEST(SlurmTask, ARunTheClusterKilledFailsWithTheReason) {
  const auto dir = freshDir("slurm_judge_killed");
  writeSummary(dir, 7, "aborted");  // the run's own summary of the SIGTERM the time limit sent
  std::ofstream(dir / "run.log") << "stopped by SIGTERM\n";
  const SlurmTaskJudgement t = judgeSlurmTask(evidence("TIMEOUT", true, 143), dir, false);
  ASSERT_EQ(t.verdict, SlurmTaskVerdict::kEnded);
  EXPECT_FALSE(t.result.completed);
  EXPECT_FALSE(t.result.aborted);
  EXPECT_EQ(t.result.failure, "killed by Slurm: TIMEOUT (its time limit (--slurm-time)), exit code 143: stopped by SIGTERM");
  EXPECT_NE(judgeSlurmTask(evidence("OUT_OF_MEMORY", true, {}), dir, false).result.failure.find("out of memory"),
            std::string::npos);
  EXPECT_NE(judgeSlurmTask(evidence("NODE_FAIL", true, {}), dir, false).result.failure.find("node failure"),
            std::string::npos);
  // Past MinJobAge without accounting: slurmstepd's note in the task's log says it.
  const SlurmTaskJudgement late =
      judgeSlurmTask(evidence("", true, 143, "*** JOB 6 ON n1 CANCELLED AT 2026-12-24T10:50:16 DUE TO TIME LIMIT ***"), dir,
                     false);
  EXPECT_NE(late.result.failure.find("TIMEOUT"), std::string::npos);
  EXPECT_FALSE(late.result.aborted);
  // A task that vanished without a trace of its end is a failure, not a success.
  const SlurmTaskJudgement lost = judgeSlurmTask(evidence("", true, {}), dir, false);
  EXPECT_FALSE(lost.result.completed);
  EXPECT_FALSE(lost.result.aborted);
}

TEST(SlurmTask, ACancelledRunIsAbortedAndOneNeverStartedIsLeftOutWhenTheCampaignStopped) {
  const auto dir = freshDir("slurm_judge_cancel");
  const SlurmTaskJudgement running = judgeSlurmTask(evidence("CANCELLED", true, 143), dir, false);
  EXPECT_TRUE(running.result.aborted);
  EXPECT_FALSE(running.result.completed);
  EXPECT_EQ(running.result.failure.rfind("cancelled (scancel), exit code 143", 0), 0U) << running.result.failure;
  // The user cancelled a waiting task: aborted, listed apart.
  const SlurmTaskJudgement waiting = judgeSlurmTask(evidence("CANCELLED", false, {}), dir, false);
  EXPECT_EQ(waiting.verdict, SlurmTaskVerdict::kEnded);
  EXPECT_TRUE(waiting.result.aborted);
  // The campaign was interrupted (it cancelled its arrays): never started, left out as locally.
  EXPECT_EQ(judgeSlurmTask(evidence("CANCELLED", false, {}), dir, true).verdict, SlurmTaskVerdict::kNeverRan);
  const SlurmTaskJudgement note =
      judgeSlurmTask(evidence("", true, 143, "*** JOB 8 ON vm CANCELLED AT 2026-12-24T10:50:44 ***"), dir, false);
  EXPECT_TRUE(note.result.aborted);
}

TEST(SlurmPaths, TheMissionAndPathKeysBecomeAbsoluteAndNothingElse) {
  CampaignArgs a;
  a.mission = "config/missions/hallway.yaml";
  a.sets = {"world=worlds/w.yaml", "airframe=/abs/a.yaml", "planner.rate_hz=5", "name=x/y"};
  const CampaignArgs abs = absoluteCampaignPaths(a, "/home/u/aerobat");
  EXPECT_EQ(abs.mission, "/home/u/aerobat/config/missions/hallway.yaml");
  EXPECT_EQ(abs.sets, (std::vector<std::string>{"world=/home/u/aerobat/worlds/w.yaml", "airframe=/abs/a.yaml",
                                                 "planner.rate_hz=5", "name=x/y"}));
  const CampaignCell cell = absoluteCellPaths({{"world", "../w2.yaml"}, {"sensor", "stereo"}}, "/home/u/aerobat");
  EXPECT_EQ(cell, (CampaignCell{{"world", "/home/u/w2.yaml"}, {"sensor", "stereo"}}));
}

TEST(SlurmCli, BackendAndSlurmFlags) {
  const CampaignArgs c = parseCampaignArgs({"m.yaml", "--runs", "2", "--out", "o", "--backend", "slurm", "--slurm-partition",
                                            "short", "--slurm-time", "00:10:00", "--slurm-arg", "--mem=2G", "--slurm-arg",
                                            "--qos=low", "--jobs", "8"});
  EXPECT_EQ(c.backend, CampaignArgs::Backend::kSlurm);
  EXPECT_EQ(c.slurm_partition, "short");
  EXPECT_EQ(c.slurm_time, "00:10:00");
  EXPECT_EQ(c.slurm_args, (std::vector<std::string>{"--mem=2G", "--qos=low"}));
  EXPECT_TRUE(c.jobs_given);
  EXPECT_EQ(parseCampaignArgs({"m.yaml", "--runs", "2", "--out", "o"}).backend, CampaignArgs::Backend::kLocal);
  for (const char* t : {"10", "10:00", "1:00:00", "2-12", "2-12:30", "2-12:30:00"}) {
    EXPECT_EQ(errorOf({"m.yaml", "--runs", "1", "--out", "o", "--backend", "slurm", "--slurm-time", t}), "") << t;
  }
  EXPECT_EQ(errorOf({"m.yaml", "--runs", "1", "--out", "o", "--backend", "slurm", "--slurm-time", "1h"}),
            "--slurm-time: '1h' is not a time limit (allowed: HH:MM:SS, MM:SS, MM, D-HH, D-HH:MM, D-HH:MM:SS)");
  EXPECT_EQ(errorOf({"m.yaml", "--runs", "1", "--out", "o", "--backend", "pbs"}),
            "--backend: 'pbs' is not allowed (allowed: local, slurm)");
  EXPECT_EQ(errorOf({"m.yaml", "--runs", "1", "--out", "o", "--slurm-time", "10"}),
            "campaign: --slurm-time needs --backend slurm");
  EXPECT_EQ(errorOf({"m.yaml", "--runs", "1", "--out", "o", "--backend", "slurm", "--slurm-partition", "a b"}),
            "--slurm-partition: 'a b' is not a partition name (one word, e.g. batch or short,long)");
}

TEST(SlurmCli, ResumeTakesOnlyWhatARerunMayChange) {
  const CampaignArgs r = parseCampaignArgs({"--resume", "out/c", "--rerun-missing", "--slurm-time", "30"});
  EXPECT_EQ(r.resume_dir, "out/c");
  EXPECT_TRUE(r.rerun_missing);
  EXPECT_EQ(r.backend, CampaignArgs::Backend::kSlurm);
  EXPECT_EQ(errorOf({"--resume", "out/c", "--runs", "3"}),
            "campaign --resume DIR: --runs is not allowed (the campaign's mission and settings are those it was submitted "
            "with; allowed: --rerun-missing, --jobs, --slurm-partition, --slurm-time, --slurm-arg)");
  EXPECT_NE(errorOf({"m.yaml", "--resume", "out/c"}).find("a mission file is not allowed"), std::string::npos);
  EXPECT_EQ(errorOf({"m.yaml", "--runs", "1", "--out", "o", "--rerun-missing"}), "campaign: --rerun-missing needs --resume DIR");
}

TEST(SlurmCli, ResumingAFolderWithoutASlurmCampaignIsABadInput) {
  const auto dir = freshDir("slurm_resume_nothing");
  CampaignArgs a;
  a.resume_dir = dir.string();
  try {
    (void)recordedSlurmCampaign(a);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no Slurm campaign there"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerobat::apps
