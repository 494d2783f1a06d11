#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/campaign_backend.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <functional>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Cli, RunDefaultsAndFlags) {
  const RunArgs d = parseRunArgs({});
  EXPECT_EQ(d.mission, "config/missions/default.yaml");
  EXPECT_EQ(d.clock, core::ClockKind::kRealtime);
  const RunArgs r = parseRunArgs({"m.yaml", "--clock", "lockstep", "--seed", "7", "--out", "o", "--set",
                                  "sensor=stereo", "--set", "goal.position=[1,2,3]", "--no-dds", "--quiet",
                                  "--inject", "overrun:planning:every=5:ms=150"});
  EXPECT_EQ(r.mission, "m.yaml");
  EXPECT_EQ(r.clock, core::ClockKind::kLockstep);
  EXPECT_EQ(r.seed.value(), 7u);
  EXPECT_EQ(r.sets.size(), 2u);
  EXPECT_TRUE(r.no_dds && r.quiet);
  ASSERT_EQ(r.injections.size(), 1u);
  EXPECT_EQ(r.injections[0].task, "planning");
  EXPECT_EQ(r.injections[0].every, 5);
  EXPECT_DOUBLE_EQ(r.injections[0].extra_ms, 150.0);
}

TEST(Cli, RunRejectsBadArguments) {
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--clock", "fast"}); }),
            "--clock: 'fast' is not allowed (allowed: realtime, lockstep)");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--seed", "x"}); }), "--seed: 'x' is not an integer");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--set", "novalue"}); }),
            "--set 'novalue': expected key=value (e.g. planner.rate_hz=10)");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--frobnicate"}); }),
            "run: unknown argument '--frobnicate' (see aerobat --help)");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--out"}); }), "--out: missing value");
}

TEST(Cli, InjectTakesEveryFaultBesideOverruns) {
  const RunArgs r = parseRunArgs({"--inject", "camera_blackout:at=8:for=1", "--inject", "overrun:planning:every=5:ms=150",
                                  "--inject", "sim_stall:ms=200:at=10"});
  ASSERT_EQ(r.injections.size(), 1u);
  ASSERT_EQ(r.faults.size(), 2u);
  EXPECT_EQ(r.faults[0].kind, core::FaultKind::kCameraBlackout);
  EXPECT_EQ(r.faults[0].text(), "camera_blackout:at=8:for=1");
  EXPECT_EQ(r.faults[1].kind, core::FaultKind::kSimStall);
  EXPECT_EQ(r.faults[1].delay_ns, 200 * core::kNsPerMs);
}

TEST(Cli, FaultInjectionErrorsNameTheEntry) {
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--inject", "crash:planning"}); }),
            "--inject 'crash:planning': unknown fault 'crash' (allowed: overrun, camera_blackout, imu_spike, "
            "imu_bias_step, frame_delay, lidar_dropout, planner_infeasible, sim_stall)");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--inject", "frame_delay:at=1:for=2"}); }),
            "--inject 'frame_delay:at=1:for=2': missing ms=M (expected frame_delay:at=T:for=S:ms=M)");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--inject", "imu_spike:at=1:accel=x:gyro=1"}); }),
            "--inject 'imu_spike:at=1:accel=x:gyro=1': accel='x' is not a finite number");
  // An overrun keeps its own grammar and errors.
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--inject", "overrun:planning"}); }),
            "--inject 'overrun:planning': expected overrun:TASK:every=K:ms=M");
}

TEST(Cli, InjectionSyntaxErrorsNameTheProblem) {
  EXPECT_EQ(errorOf([] { (void)parseInjection("overrun:planning:5:150"); }),
            "--inject 'overrun:planning:5:150': expected every=K as the third field");
  EXPECT_EQ(errorOf([] { (void)parseInjection("crash:planning"); }),
            "--inject 'crash:planning': expected overrun:TASK:every=K:ms=M");
  EXPECT_EQ(errorOf([] { (void)parseInjection("overrun:planning:every=0:ms=5"); }),
            "--inject 'overrun:planning:every=0:ms=5' every: 0 is out of range (allowed: 1 to 1000000000)");
  EXPECT_EQ(errorOf([] { (void)parseInjection("overrun:planning:every=2:ms=-1"); }),
            "--inject 'overrun:planning:every=2:ms=-1': ms must be in (0, 10000]");
}

TEST(Cli, CampaignVaryLists) {
  const CampaignArgs c = parseCampaignArgs({"m.yaml", "--runs", "10", "--vary", "sensor=lidar,stereo", "--vary",
                                            "planner.horizon=time,frontier_midpoint", "--out", "o", "--jobs", "2"});
  ASSERT_EQ(c.varies.size(), 2u);
  EXPECT_EQ(c.varies[0].first, "sensor");
  EXPECT_EQ(c.varies[0].second, (std::vector<std::string>{"lidar", "stereo"}));
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--out", "o"}); }), "campaign: --runs N is required");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--runs", "2", "--out", "o", "--vary", "sensor="}); }),
            "--vary 'sensor=': expected key=v1,v2,... (e.g. sensor=lidar,stereo)");
}

TEST(Cli, ExecTimeIsALockstepOptionOfRunAndCampaign) {
  EXPECT_FALSE(parseRunArgs({"--clock", "lockstep"}).exec_time_measured);
  EXPECT_TRUE(parseRunArgs({"--clock", "lockstep", "--exec-time", "measured"}).exec_time_measured);
  EXPECT_FALSE(parseRunArgs({"--clock", "lockstep", "--exec-time", "injected"}).exec_time_measured);
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--clock", "lockstep", "--exec-time", "cpu"}); }),
            "--exec-time: 'cpu' is not allowed (allowed: injected, measured)");
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--exec-time", "measured"}); }),
            "--exec-time measured: applies to --clock lockstep only (real time measures itself)");
  const CampaignArgs c = parseCampaignArgs({"m.yaml", "--runs", "2", "--out", "o", "--exec-time", "measured"});
  EXPECT_TRUE(c.exec_time_measured);
  const std::vector<std::string> a = campaignRunArguments(c, {}, CampaignJob{0, 0, 1, "o/x/seed_1"});
  ASSERT_GE(a.size(), 2u);
  EXPECT_EQ(a[a.size() - 2], "--exec-time");
  EXPECT_EQ(a.back(), "measured");
  EXPECT_NE(errorOf([] { (void)parseCampaignArgs({"--resume", "o", "--exec-time", "measured"}); }), "");
}

TEST(Cli, RenderAndTrimAndMonitor) {
  const RenderArgs r = parseRenderArgs({"w.yaml", "--pose", "1,2,1.5,0.3", "--out", "d"});
  EXPECT_DOUBLE_EQ(r.z, 1.5);
  EXPECT_DOUBLE_EQ(r.yaw, 0.3);
  EXPECT_EQ(errorOf([] { (void)parseRenderArgs({"w.yaml", "--pose", "1,2", "--out", "d"}); }),
            "--pose '1,2': expected x,y,z,yaw");
  EXPECT_DOUBLE_EQ(parseTrimArgs({"a.yaml", "--speed", "6"}).speed_mps, 6.0);
  EXPECT_EQ(errorOf([] { (void)parseTrimArgs({"a.yaml"}); }), "trim: --speed V is required");
  const MonitorArgs m = parseMonitorArgs({"--once", "--json", "--duration", "3", "--domain", "4"});
  EXPECT_TRUE(m.once && m.json);
  EXPECT_EQ(m.domain, 4);
  EXPECT_EQ(m.interface, "lo");  // the shipped missions' (DESIGN.md §6)
  EXPECT_TRUE(m.trace_path.empty());
  EXPECT_EQ(parseMonitorArgs({"--trace", "t.csv"}).trace_path, "t.csv");
  EXPECT_EQ(errorOf([] { (void)parseMonitorArgs({"--trace"}); }), "--trace: missing value");
  EXPECT_EQ(parseMonitorArgs({"--interface", "eth0"}).interface, "eth0");
  EXPECT_EQ(parseMonitorArgs({"--interface", "127.0.0.1"}).interface, "127.0.0.1");
  EXPECT_EQ(errorOf([] { (void)parseMonitorArgs({"--interface", "lo\"/><x"}); }),
            "--interface: 'lo\"/><x' is not an interface name or address (e.g. lo, eth0)");
}

TEST(Cli, CampaignSeedsMustAllBeInTheSeedRange) {
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--runs", "2", "--seed", "2000000000", "--out", "o"}); }),
            "campaign: --seed 2000000000 with --runs 2 would use seeds up to 2000000001 (allowed: 0 to 2000000000)");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--seed", "1999999999", "--runs", "2", "--out", "o"}); }),
            "");
}

TEST(Cli, AnEmptyOutDirIsRefused) {
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--out", ""}); }), "--out: empty directory name");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--runs", "1", "--out", ""}); }),
            "--out: empty directory name");
  EXPECT_EQ(errorOf([] { (void)parseRenderArgs({"w.yaml", "--pose", "1,2,1,0", "--out", ""}); }),
            "--out: empty directory name");
}

TEST(Cli, AnEmptySetValueIsRefusedNamingTheKey) {
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--set", "sensor="}); }),
            "--set 'sensor=': empty value for sensor (expected key=value with a non-empty value)");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--runs", "1", "--out", "o", "--set", "planner.rate_hz="}); }),
            "--set 'planner.rate_hz=': empty value for planner.rate_hz (expected key=value with a non-empty value)");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--runs", "1", "--out", "o", "--vary", "sensor=lidar,"}); }),
            "--vary 'sensor=lidar,': empty value in the list of sensor");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"m.yaml", "--runs", "1", "--out", "o", "--vary", "sensor=,lidar"}); }),
            "--vary 'sensor=,lidar': empty value in the list of sensor");
}

TEST(Cli, MonitorDurationMustBeFiniteAndAtMostAWeek) {
  for (const char* bad : {"inf", "1e300", "nan", "-inf", "604801"}) {
    const std::string msg = errorOf([bad] { (void)parseMonitorArgs({"--duration", bad}); });
    EXPECT_NE(msg.find("--duration"), std::string::npos) << bad << ": " << msg;
  }
  EXPECT_EQ(errorOf([] { (void)parseMonitorArgs({"--duration", "inf"}); }),
            "--duration: 'inf' is not allowed (allowed: more than 0 up to 604800 seconds; leave it out to run until Ctrl-C)");
  EXPECT_DOUBLE_EQ(parseMonitorArgs({"--duration", "604800"}).duration_s, 604800.0);
}

TEST(Cli, RenderPoseMustBeFinite) {
  for (const char* pose : {"8,9.6,1.5,nan", "inf,9.6,1.5,0", "8,-inf,1.5,0", "8,9.6,NaN,0"}) {
    const std::string msg = errorOf([pose] { (void)parseRenderArgs({"w.yaml", "--pose", pose, "--out", "d"}); });
    EXPECT_NE(msg.find("is not a finite number"), std::string::npos) << pose << ": " << msg;
  }
  EXPECT_EQ(errorOf([] { (void)parseRenderArgs({"w.yaml", "--pose", "8,9.6,1.5,nan", "--out", "d"}); }),
            "--pose yaw: 'nan' is not a finite number");
}

// Found by the cli fuzz target (tests/fuzz/regressions/cli/run_empty_mission_name.txt):
// `run ""` failed later with ": file not found", naming nothing.
TEST(Cli, AnEmptyFileNameIsRefusedNamingTheCommand) {
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({""}); }), "run: empty file name (expected MISSION.yaml)");
  EXPECT_EQ(errorOf([] { (void)parseCampaignArgs({"", "--runs", "1", "--out", "o"}); }),
            "campaign: empty file name (expected MISSION.yaml)");
  EXPECT_EQ(errorOf([] { (void)parseRenderArgs({"", "--pose", "1,2,1,0", "--out", "o"}); }),
            "render: empty file name (expected WORLD.yaml)");
  EXPECT_EQ(errorOf([] { (void)parseTrimArgs({"", "--speed", "6"}); }), "trim: empty file name (expected AIRFRAME.yaml)");
}

/// parseCommandLine over a whole argv, as main() calls it.
CommandLine parseArgv(std::vector<const char*> args) {
  args.insert(args.begin(), "aerobat");
  return parseCommandLine(static_cast<int>(args.size()), args.data());
}

TEST(Cli, CommandLineDispatchesToEachCommandsParser) {
  EXPECT_FALSE(std::get<HelpArgs>(parseArgv({})).requested);
  EXPECT_TRUE(std::get<HelpArgs>(parseArgv({"--help"})).requested);
  EXPECT_TRUE(std::get<HelpArgs>(parseArgv({"summarize", "-h"})).requested);
  EXPECT_EQ(std::get<RunArgs>(parseArgv({"run", "m.yaml", "--seed", "3"})).seed.value(), 3u);
  EXPECT_EQ(std::get<CampaignArgs>(parseArgv({"campaign", "m.yaml", "--runs", "2", "--out", "o"})).runs, 2);
  EXPECT_EQ(std::get<MonitorArgs>(parseArgv({"monitor", "--domain", "4"})).domain, 4);
  EXPECT_EQ(std::get<RenderArgs>(parseArgv({"render", "w.yaml", "--pose", "1,2,1,0", "--out", "o"})).world, "w.yaml");
  EXPECT_EQ(std::get<TrimArgs>(parseArgv({"trim", "a.yaml", "--speed", "6"})).airframe, "a.yaml");
  EXPECT_EQ(std::get<SummarizeArgs>(parseArgv({"summarize", "out/run"})).dir, "out/run");
  EXPECT_EQ(errorOf([] { (void)parseArgv({"fly"}); }), "unknown command 'fly' (see aerobat --help)");
  EXPECT_EQ(errorOf([] { (void)parseArgv({"summarize", "a", "b"}); }),
            "summarize: expected one run folder, DIR (usage: aerobat summarize DIR)");
}

// `aerobat CMD --help` (-h, `aerobat help CMD`) for every command: its own usage and options.
TEST(Cli, EveryCommandHasItsOwnHelp) {
  const std::vector<std::pair<const char*, std::vector<const char*>>> commands = {
      {"run", {"--clock", "--seed", "--out", "--set", "--inject", "--exec-time", "--record-problems", "--no-dds",
               "--quiet", "--print-wiring"}},
      {"campaign", {"--runs", "--vary", "--set", "--jobs", "--exec-time", "--out", "--seed", "--backend",
                    "--slurm-partition", "--slurm-time", "--slurm-arg", "--resume", "--rerun-missing"}},
      {"monitor", {"--domain", "--interface", "--duration", "--once", "--json", "--trace"}},
      {"render", {"--pose", "--out", "--set"}},
      {"trim", {"--speed"}},
      {"summarize", {}},
  };
  for (const auto& [command, flags] : commands) {
    for (const char* help : {"--help", "-h"}) {
      const auto h = std::get<HelpArgs>(parseArgv({command, help}));
      EXPECT_TRUE(h.requested);
      EXPECT_NE(h.text.find(std::string("usage: aerobat ") + command), std::string::npos) << command << "\n" << h.text;
      for (const char* flag : flags) {
        EXPECT_NE(h.text.find(std::string("  ") + flag), std::string::npos) << command << " " << flag << "\n" << h.text;
      }
    }
    EXPECT_EQ(std::get<HelpArgs>(parseArgv({"help", command})).text, std::get<HelpArgs>(parseArgv({command, "-h"})).text);
  }
  // Help wins over what follows it; what precedes it is still checked as it is parsed.
  EXPECT_TRUE(std::get<HelpArgs>(parseArgv({"run", "--help", "--clock", "fast"})).requested);
  EXPECT_EQ(errorOf([] { (void)parseArgv({"run", "--clock", "fast", "--help"}); }),
            "--clock: 'fast' is not allowed (allowed: realtime, lockstep)");
  // The overview: `aerobat --help`, `-h`, `help`, `help` with anything else.
  EXPECT_TRUE(std::get<HelpArgs>(parseArgv({"help"})).text.empty());
  EXPECT_TRUE(std::get<HelpArgs>(parseArgv({"-h"})).text.empty());
  EXPECT_TRUE(std::get<HelpArgs>(parseArgv({"help", "fly"})).text.empty());
  // The parse helpers take no --help (parseCommandLine answers it).
  EXPECT_EQ(errorOf([] { (void)parseRunArgs({"--help"}); }), "run: unknown argument '--help' (see aerobat --help)");
}

// The parser underneath is CLI11: its own errors come out as our one line, never its blurb.
TEST(Cli, ParserErrorsAreOneLine) {
  EXPECT_EQ(errorOf([] { (void)parseArgv({"campaign", "m.yaml", "--runs"}); }), "--runs: missing value");
  EXPECT_EQ(errorOf([] { (void)parseArgv({"run", "--quiet=yes"}); }),
            "run: unknown argument '--quiet=yes' (see aerobat --help)");
  EXPECT_EQ(errorOf([] { (void)parseArgv({"monitor", "extra"}); }), "monitor: unknown argument 'extra' (see aerobat --help)");
  EXPECT_EQ(errorOf([] { (void)parseArgv({"trim", "-x", "--speed", "6"}); }),
            "trim: unknown argument '-x' (see aerobat --help)");
  // A value that looks like a flag is still the value (as before).
  EXPECT_EQ(errorOf([] { (void)parseArgv({"run", "--seed", "-5"}); }),
            "--seed: -5 is out of range (allowed: 0 to 2000000000)");
  EXPECT_EQ(std::get<RunArgs>(parseArgv({"run", "--set", "a=-1"})).sets.front(), "a=-1");
  // Repeated options: the last value wins, lists keep every value in order.
  const auto r = std::get<RunArgs>(parseArgv({"run", "--seed", "1", "--seed", "2", "--set", "a=1", "--set", "b=2"}));
  EXPECT_EQ(r.seed.value(), 2U);
  EXPECT_EQ(r.sets, (std::vector<std::string>{"a=1", "b=2"}));
  // --flag=value, as CLI11 takes it.
  EXPECT_EQ(std::get<RunArgs>(parseArgv({"run", "--out=o", "--seed=4"})).out_dir, "o");
}

#ifdef AEROBAT_EXE
/// `aerobat ARGS` through the shell, one of its streams read (the other to /dev/null).
test::ProcResult runStream(const std::string& args, bool read_stderr) {
  const std::string cmd = std::string(AEROBAT_EXE) + " " + args + (read_stderr ? " 2>&1 >/dev/null" : " 2>/dev/null");
  test::ProcResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(CliExe, HelpOnStdoutExitZeroErrorsOneLineOnStderrExitTwo) {
  for (const char* command : {"run", "campaign", "monitor", "render", "trim", "summarize"}) {
    const test::ProcResult h = runStream(std::string(command) + " --help", false);
    EXPECT_EQ(h.code, 0) << command;
    EXPECT_NE(h.out.find(std::string("usage: aerobat ") + command), std::string::npos) << h.out;
  }
  const test::ProcResult o = runStream("--help", false);
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("aerobat COMMAND --help"), std::string::npos) << o.out;
  for (const char* bad : {"run --frobnicate", "campaign m.yaml --runs", "monitor --domain 999", "fly", "trim a.yaml"}) {
    const test::ProcResult e = runStream(bad, true);
    EXPECT_EQ(e.code, 2) << bad;
    EXPECT_EQ(std::count(e.out.begin(), e.out.end(), '\n'), 1) << bad << ": " << e.out;
    EXPECT_EQ(e.out.rfind("aerobat: ", 0), 0U) << bad << ": " << e.out;
  }
}
#endif

}  // namespace
}  // namespace aerobat::apps
