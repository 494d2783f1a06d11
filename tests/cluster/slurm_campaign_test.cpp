// `aerobat campaign --backend slurm` on a real one-node Slurm cluster: run only under
// tests/cluster/slurm_cluster.sh, which starts the cluster (SLURM_CONF, CPUs=2,
// MaxArraySize=4, KillWait=5) and stops it afterwards.
//   SlurmCampaignFlights.*  real lockstep flights (ctest holds the realtime_cpu lock)
//   SlurmCampaignFaults.*   stand-in runs (shell scripts) that hang, to be timed out, cancelled
//                           or interrupted
#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "aerobat/apps/campaign_command.hpp"
#include "aerobat/apps/slurm_client.hpp"
#include "child_process.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::readFile;
using test::sourceDir;

std::filesystem::path freshDir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// `aerobat ARGS` run by the shell in the source tree (relative mission and --set paths).
test::ProcResult aerobatInSourceDir(const std::string& args) {
  const std::string cmd = "cd " + sourceDir().string() + " && " + AEROBAT_EXE + " " + args + " 2>&1";
  test::ProcResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (fgets(buf, sizeof(buf), p)) r.out += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// table.json without the figures that measure this machine's wall clock: each value of those
/// keys (up to the next ',', '}' or ']') becomes '_'. (Not std::regex: GCC 12 under ASan warns
/// maybe-uninitialized inside it, which -Werror made a failed `make asan`.)
std::string withoutWallClock(const std::string& json) {
  std::string out = json;
  for (const char* key : {"wall_s", "mean_wall_s", "speedup_vs_realtime", "solve_p50_ms"}) {
    const std::string quoted = std::string("\"") + key + "\":";
    for (std::size_t at = out.find(quoted); at != std::string::npos; at = out.find(quoted, at + 1)) {
      const std::size_t from = at + quoted.size();
      const std::size_t to = out.find_first_of(",}]", from);
      out.replace(from, (to == std::string::npos ? out.size() : to) - from, "_");
    }
  }
  return out;
}

/// The job ids of the arrays a campaign in `out` submitted.
std::vector<std::string> arrayIds(const std::filesystem::path& out) {
  std::vector<std::string> ids;
  const YAML::Node rec = YAML::LoadFile((out / "slurm" / "campaign.json").string());
  for (const auto& a : rec["arrays"]) ids.push_back(a["job_id"].as<std::string>());
  return ids;
}

bool waitFor(const std::function<bool()>& cond, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return cond();
}

TEST(SlurmCampaignFlights, TheTablesEqualTheLocalBackendsForTheSameGridAndSeeds) {
  const auto base = freshDir("slurm_vs_local");
  // 2 settings x 3 seeds of a short flight: the first setting ends on its 3 s time limit,
  // the second reaches the goal (about 6 s). Mission and --set path relative to the source
  // tree, where this runs: the nodes must get them absolute.
  const std::string grid = "campaign config/missions/straight_features.yaml --runs 3 --seed 4 --vary time_limit_s=3,20 "
                           "--set airframe=config/airframes/edge540.yaml";
  const auto local = aerobatInSourceDir(grid + " --jobs 2 --out " + (base / "local").string());
  ASSERT_EQ(local.code, 0) << local.out;
  const auto slurm = aerobatInSourceDir(grid + " --backend slurm --slurm-partition main --slurm-arg --cpus-per-task=1 --out " +
                                        (base / "slurm").string());
  ASSERT_EQ(slurm.code, 0) << slurm.out;

  const std::string lj = readFile(base / "local" / "table.json"), sj = readFile(base / "slurm" / "table.json");
  EXPECT_EQ(withoutWallClock(sj), withoutWallClock(lj));
  const YAML::Node l = YAML::Load(lj), s = YAML::Load(sj);
  ASSERT_EQ(s["cells"].size(), 2U);
  EXPECT_EQ(s["cells"][0]["outcomes"]["timeout"].as<int>(), 3);
  EXPECT_EQ(s["cells"][1]["outcomes"]["reached"].as<int>(), 3);
  for (std::size_t c = 0; c < 2; ++c) {
    ASSERT_EQ(s["cells"][c]["run_results"].size(), 3U);
    for (std::size_t r = 0; r < 3; ++r) {
      const YAML::Node sr = s["cells"][c]["run_results"][r], lr = l["cells"][c]["run_results"][r];
      EXPECT_EQ(sr["outcome"].as<std::string>(), lr["outcome"].as<std::string>());
      EXPECT_EQ(sr["flight_time_s"].as<double>(), lr["flight_time_s"].as<double>());
      EXPECT_GT(sr["wall_s"].as<double>(), 0.0);  // from the task's end record
      const auto dir = base / "slurm" / s["cells"][c]["folder"].as<std::string>() / ("seed_" + std::to_string(4 + r));
      EXPECT_TRUE(std::filesystem::exists(dir / "report.svg")) << dir;
      EXPECT_TRUE(std::filesystem::exists(dir / "run.log")) << dir;
    }
  }
  // 6 runs on a cluster whose MaxArraySize is 4: two arrays.
  EXPECT_EQ(arrayIds(base / "slurm").size(), 2U) << slurm.out;
  EXPECT_NE(slurm.out.find("slurm: 0 pending, 0 running, 6 done, 0 failed, 0 aborted"), std::string::npos) << slurm.out;
  EXPECT_NE(slurm.out.find("[   6/6]"), std::string::npos) << slurm.out;
  EXPECT_EQ(readFile(base / "slurm" / "table.md").substr(0, 200), readFile(base / "local" / "table.md").substr(0, 200));
}

TEST(SlurmCampaignFlights, ResumeCollectsACampaignWhoseSubmittingProcessWasKilled) {
  const auto base = freshDir("slurm_resume");
  const auto out = base / "c";
  test::Child c = test::spawn({"campaign", test::hallway(), "--runs", "3", "--set", "time_limit_s=2", "--backend", "slurm",
                               "--out", out.string()},
                              base, "campaign");
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(waitFor([&] { return readFile(c.out).find("Slurm job array(s)") != std::string::npos; },
                      std::chrono::seconds(60)))
      << readFile(c.out) << readFile(c.err);
  kill(c.pid, SIGKILL);
  EXPECT_EQ(test::waitExit(c, std::chrono::seconds(10)), -2);
  EXPECT_FALSE(std::filesystem::exists(out / "table.json"));

  const auto r = test::runExe("campaign --resume " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resumed"), std::string::npos) << r.out;
  const YAML::Node j = YAML::LoadFile((out / "table.json").string());
  EXPECT_EQ(j["cells"][0]["runs"].as<int>(), 3);
  EXPECT_EQ(j["cells"][0]["completed"].as<int>(), 3);
  EXPECT_EQ(j["cells"][0]["outcomes"]["timeout"].as<int>(), 3);
  EXPECT_EQ(j["mission"].as<std::string>(), test::hallway());
}

TEST(SlurmCampaignFlights, RerunMissingSubmitsOnlyTheRunsWithoutAResult) {
  const auto out = freshDir("slurm_rerun") / "c";
  const auto first = test::runExe("campaign " + test::hallway() + " --runs 3 --set time_limit_s=2 --backend slurm --jobs 1 "
                                  "--out " + out.string());
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_NE(first.out.find("1 running at a time"), std::string::npos) << first.out;
  EXPECT_EQ(first.out.find("2 running,"), std::string::npos) << "--jobs 1 throttles the array: " << first.out;
  std::filesystem::remove(out / "runs" / "seed_2" / "summary.json");
  const auto again = test::runExe("campaign --resume " + out.string() + " --rerun-missing");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("1 run(s) without a result to submit again"), std::string::npos) << again.out;
  const std::string list = readFile(out / "slurm" / "rerun_1.txt");
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), 1) << list;
  EXPECT_NE(list.find("seed_2 "), std::string::npos) << list;
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / "seed_2" / "summary.json"));
  const YAML::Node j = YAML::LoadFile((out / "table.json").string());
  EXPECT_EQ(j["cells"][0]["completed"].as<int>(), 3);
  EXPECT_EQ(arrayIds(out).size(), 2U);
}

/// A stand-in for `aerobat run`: the seeds in `hang` sleep until signalled (exit 143), the
/// others write a summary of a reached goal and exit 0.
std::filesystem::path fakeRun(const std::filesystem::path& dir, const std::string& hang) {
  const auto script = dir / "fake_run.sh";
  std::ofstream(script) << "#!/bin/sh\n"
                           "while [ $# -gt 0 ]; do case \"$1\" in --seed) seed=$2; shift;; --out) out=$2; shift;; esac; "
                           "shift; done\n"
                           "case ' "
                        << hang
                        << " ' in *\" $seed \"*) echo hanging; trap 'kill $! 2>/dev/null; exit 143' TERM; sleep 600 & "
                           "wait $!; exit 0;; esac\n"
                           "printf '{\"seed\":%s,\"outcome\":\"reached\",\"success\":true,\"goal_distance_m\":0.4,"
                           "\"flight_time_s\":6.5,\"min_clearance_m\":1,\"estimation\":{},\"planner\":{},\"tasks\":{}}' "
                           "\"$seed\" > \"$out/summary.json\"\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  return script;
}

CampaignArgs fakeCampaign(const std::filesystem::path& out, long runs) {
  CampaignArgs a;
  a.mission = test::hallway();
  a.runs = runs;
  a.out_dir = out.string();
  a.backend = CampaignArgs::Backend::kSlurm;
  return a;
}

bool hanging(const std::filesystem::path& out, int seed) {
  return readFile(out / "runs" / ("seed_" + std::to_string(seed)) / "run.log").find("hanging") != std::string::npos;
}

TEST(SlurmCampaignFaults, ARunPastItsTimeLimitFailsWithTheReasonAndTheOthersCount) {
  const auto base = freshDir("slurm_timeout");
  CampaignArgs a = fakeCampaign(base / "c", 3);
  a.slurm_time = "1";  // a minute: Slurm's smallest
  EXPECT_EQ(campaignCommand(a, fakeRun(base, "2")), 1);
  const YAML::Node c = YAML::LoadFile((base / "c" / "table.json").string())["cells"][0];
  EXPECT_EQ(c["runs"].as<int>(), 3);
  EXPECT_EQ(c["successes"].as<int>(), 2);
  EXPECT_EQ(c["crashed"].as<int>(), 1);
  EXPECT_EQ(c["aborted"].as<int>(), 0);
  ASSERT_EQ(c["failed_seeds"].size(), 1U);
  EXPECT_EQ(c["failed_seeds"][0].as<int>(), 2);
  const std::string failure = c["run_results"][1]["failure"].as<std::string>();
  EXPECT_EQ(failure.rfind("killed by Slurm: TIMEOUT", 0), 0U) << failure;
}

TEST(SlurmCampaignFaults, ARunTheUserCancelsIsAbortedAndListedApart) {
  const auto base = freshDir("slurm_user_cancel");
  const auto out = base / "c";
  std::thread user([&] {
    if (!waitFor([&] { return hanging(out, 1); }, std::chrono::seconds(120))) return;
    std::string why;
    // Run 1 of a one-setting campaign is task 0 of its first array.
    (void)SlurmClient().cancel({arrayIds(out).at(0) + "_0"}, why);
  });
  const int code = campaignCommand(fakeCampaign(out, 3), fakeRun(base, "1"));
  user.join();
  EXPECT_EQ(code, 1);
  const YAML::Node c = YAML::LoadFile((out / "table.json").string())["cells"][0];
  EXPECT_EQ(c["runs"].as<int>(), 3);
  EXPECT_EQ(c["aborted"].as<int>(), 1);
  EXPECT_EQ(c["crashed"].as<int>(), 0);
  EXPECT_EQ(c["successes"].as<int>(), 2);
  EXPECT_DOUBLE_EQ(c["success_rate"].as<double>(), 1.0);  // 2 of the 2 that ended on their own
  ASSERT_EQ(c["aborted_seeds"].size(), 1U);
  EXPECT_EQ(c["aborted_seeds"][0].as<int>(), 1);
  EXPECT_NE(c["run_results"][0]["failure"].as<std::string>().find("cancelled (scancel)"), std::string::npos);
  EXPECT_NE(readFile(out / "table.md").find("1 run(s) aborted"), std::string::npos);
}

TEST(SlurmCampaignFaults, AnInterruptCancelsTheArraysAndWritesTheTablesOfWhatFinished) {
  const auto base = freshDir("slurm_interrupt");
  const auto out = base / "c";
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  std::thread stopper([&] {
    pthread_sigmask(SIG_BLOCK, &term, nullptr);
    // Both CPUs busy with runs 1 and 2; runs 3 and 4 wait in the queue.
    (void)waitFor([&] { return hanging(out, 1) && hanging(out, 2); }, std::chrono::seconds(120));
    kill(getpid(), SIGTERM);
  });
  const int code = campaignCommand(fakeCampaign(out, 4), fakeRun(base, "1 2 3 4"));
  stopper.join();
  EXPECT_EQ(code, 1);
  const YAML::Node c = YAML::LoadFile((out / "table.json").string())["cells"][0];
  EXPECT_EQ(c["runs"].as<int>(), 2);  // the two that never started are left out
  EXPECT_EQ(c["aborted"].as<int>(), 2);
  EXPECT_EQ(c["crashed"].as<int>(), 0);
  // Nothing of the campaign is left in the queue but cancelled tasks.
  const auto states = SlurmClient().queue(arrayIds(out));
  ASSERT_TRUE(states.has_value());
  for (const auto& [task, state] : *states) EXPECT_EQ(state, "CANCELLED") << task;
  EXPECT_FALSE(std::filesystem::exists(out / "runs" / "seed_3" / "run.log"));
}

}  // namespace
}  // namespace aerobat::apps
