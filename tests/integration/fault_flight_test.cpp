// Run-time faults in whole lockstep flights (README, Faults): each acts where the real fault
// would and the stack's answer is the documented one — a 1 s camera blackout carried by IMU
// propagation (S-UKF-LG), discarded plans first bridged by the last policy and then by the
// level-flight hold, a sim stall as an exact virtual overrun — with its `fault` events at start
// and end and complete outputs; the mission key `faults:` validated naming its entry, and swept
// by `campaign --vary`. Lockstep flights are deterministic: the assertions are exact where the
// fault's timing is, with margins where the flight's numbers are.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"
#include "aerobat/apps/run_outputs.hpp"
#include "aerobat/core/config.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

namespace fs = std::filesystem;
using core::EventKind;
using core::FaultKind;
using core::FaultPhase;
using core::kNsPerMs;
using core::TimeNs;
using test::hallway;
using test::readFile;

RunArgs lockstep() {
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  args.no_dds = true;
  return args;
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

/// The fault events of a log: (kind, phase, task, run time).
struct FaultEvent {
  FaultKind kind;
  FaultPhase phase;
  std::string task;
  TimeNs t_ns;
};
std::vector<FaultEvent> faultEvents(const FlightLog& log) {
  std::vector<FaultEvent> out;
  for (const auto& e : log.events) {
    if (e.kind == EventKind::kFault) out.push_back({e.fault, e.fault_phase, std::string(e.taskName()), e.t_ns});
  }
  return out;
}

/// The lines of events.jsonl, each parsed (a line that is not JSON fails the test).
std::vector<nlohmann::json> eventLines(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

/// trajectory.csv as columns by name; every row must have the header's field count.
std::map<std::string, std::vector<double>> trajectoryColumns(const fs::path& file) {
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  for (std::string line; std::getline(in, line);) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string v; std::getline(ls, v, ','); ++i) {
      if (i < names.size()) cols[names[i]].push_back(std::stod(v));
    }
    EXPECT_EQ(i, names.size()) << "ragged row: " << line;
  }
  return cols;
}

TEST(FaultFlight, AOneSecondCameraBlackoutOnTheUkfIsCarriedByImuPropagation) {
  // The mission key, as --set writes it; the flight through `run --out` so its files are checked.
  const fs::path out = freshDir("fault_camera_blackout");
  RunArgs args = lockstep();
  args.mission = hallway();
  args.seed = 1;
  args.sets = {"estimator=ukf", "faults=camera_blackout:at=4:for=1"};
  args.out_dir = out.string();
  ASSERT_EQ(runCommand(args), 0);

  const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(summary.at("outcome"), "reached") << "a 1 s blackout is within what IMU propagation carries";
  EXPECT_EQ(summary.at("estimation").at("divergences"), 0);
  EXPECT_EQ(nlohmann::json::parse(readFile(out / "run.json")).at("faults"),
            nlohmann::json::array({"camera_blackout:at=4:for=1"}));

  // Its events, named, at T and T + S.
  std::vector<nlohmann::json> faults;
  for (const auto& e : eventLines(out / "events.jsonl")) {
    if (e.at("kind") == "fault") faults.push_back(e);
  }
  ASSERT_EQ(faults.size(), 2U);
  EXPECT_EQ(faults[0].at("fault"), "camera_blackout");
  EXPECT_EQ(faults[0].at("phase"), "start");
  EXPECT_EQ(faults[0].at("task"), "sim");
  EXPECT_DOUBLE_EQ(faults[0].at("t_s").get<double>(), 4.0);
  EXPECT_EQ(faults[1].at("phase"), "end");
  EXPECT_DOUBLE_EQ(faults[1].at("t_s").get<double>(), 5.0);
  EXPECT_EQ(faults[1].at("detail"), "camera_blackout:at=4:for=1");

  // No features from a black frame: the tracked count is 0 through the blackout (from the first
  // black frame on) and back after it; the error grows on IMU alone but stays small.
  const auto cols = trajectoryColumns(out / "trajectory.csv");
  const auto& t = cols.at("t");
  const auto& features = cols.at("features_tracked");
  const auto& err = cols.at("est_pos_err_m");
  ASSERT_GT(t.size(), 900U);
  double max_before = 0, max_in = 0, max_after = 0, err_end = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= 3.5 && t[i] < 4.0) max_before = std::max(max_before, features[i]);
    if (t[i] >= 4.05 && t[i] < 5.0) max_in = std::max(max_in, features[i]);
    if (t[i] >= 5.05 && t[i] < 6.0) max_after = std::max(max_after, features[i]);
    if (std::abs(t[i] - 5.0) < 1e-6) err_end = err[i];
  }
  EXPECT_GT(max_before, 20.0);
  EXPECT_EQ(max_in, 0.0);
  EXPECT_GT(max_after, 20.0);
  EXPECT_LT(err_end, 1.0) << "position error at the end of the blackout";

  // The other outputs are there and whole.
  for (const char* f : {"plans.csv", "timing.csv", "map.bt", "report.svg"}) EXPECT_GT(fs::file_size(out / f), 0U) << f;
}

/// The default mission's first left corner, the camera black for 1 s at 10 s (seed 16, one of
/// the seeds this cost before): the stereo map stops growing with its frontier 2–3 m ahead. With
/// the sensing gap (planner.sensing_gap_s, on by default) the planner dead-reckons past it up
/// the new corridor and the flight goes on; without it every plan to the stale frontier fails,
/// the last policy runs out and the level hold meets the wall (docs/usage.md, sensing gaps).
TEST(FaultFlight, ACameraBlackoutInTheDefaultMissionsFirstCornerIsFlownThroughTheSensingGap) {
  const auto fly = [](const std::string& gap_s, FlightLog& log) {
    const Mission m = loadMission(test::sourceDir() / "config/missions/default.yaml",
                                  {"time_limit_s=14", "faults=camera_blackout:at=10:for=1",
                                   "planner.sensing_gap_s=" + gap_s},
                                  16);
    return flyMission(m, lockstep(), &log);
  };
  FlightLog with_log;
  const RunSummary with = fly("0.3", with_log);
  EXPECT_EQ(with.outcome, core::Outcome::kTimeout) << "still flying at the time limit, 3 s after the blackout";
  int gap_cycles = 0;
  for (const auto& p : with_log.plans) {
    if (p->horizon_rule != "sensing_gap") continue;
    ++gap_cycles;
    const double t = core::nsToSeconds(p->header.t_sample_ns);
    EXPECT_GT(t, 10.3) << "a gap only once the map is 0.3 s old";
    EXPECT_LT(t, 11.6) << "and over 0.5 s after the frames are back";
    EXPECT_GT(p->map_age_s, 0.0);
  }
  EXPECT_GE(gap_cycles, 3);
  ASSERT_FALSE(with_log.truth.empty());
  const Eigen::Vector3d p_end = with_log.truth.back().x.head<3>();
  EXPECT_GT(p_end.y(), 14.0) << "up the second leg, past the corner";

  FlightLog without_log;
  EXPECT_EQ(fly("0", without_log).outcome, core::Outcome::kCollided) << "what the sensing gap saves";
}

TEST(FaultFlight, DiscardedPlansLeaveControlOnItsLastPolicyThenOnTheLevelHold) {
  // Three cycles (0.6 s): the last feasible policy still covers the gap; the flight goes on.
  {
    const Mission m = loadMission(hallway(), {"faults=planner_infeasible:at=3:cycles=3"}, 1);
    FlightLog log;
    const RunSummary s = flyMission(m, lockstep(), &log);
    EXPECT_EQ(s.outcome, core::Outcome::kReached);
    int discarded = 0;
    for (const auto& p : log.plans) {
      // The cycles released at 3.0, 3.2 and 3.4 s (a plan's t_sample is its estimate's, 10 ms before).
      const double t_s = core::nsToSeconds(p->header.t_sample_ns);
      const bool in = t_s > 2.95 && t_s < 3.45;
      if (in) {
        EXPECT_FALSE(p->feasible);
        EXPECT_EQ(p->failure, "injected fault: planner_infeasible");
        ++discarded;
      } else {
        EXPECT_NE(p->failure, "injected fault: planner_infeasible");
      }
    }
    EXPECT_EQ(discarded, 3);
    const auto ev = faultEvents(log);
    ASSERT_EQ(ev.size(), 2U);
    EXPECT_EQ(ev[0].task, "planning");
    EXPECT_EQ(ev[0].kind, FaultKind::kPlannerInfeasible);
    EXPECT_EQ(ev[0].t_ns, 3000 * kNsPerMs);
    EXPECT_EQ(ev[1].phase, FaultPhase::kEnd);
    EXPECT_EQ(ev[1].t_ns, 3600 * kNsPerMs);
    EXPECT_EQ(std::count_if(log.events.begin(), log.events.end(),
                            [](const core::Event& e) { return e.kind == EventKind::kNoPolicy; }),
              0);
  }
  // Eight cycles (1.6 s) outlast the last policy: control falls back to the level-flight hold.
  {
    const Mission m = loadMission(hallway(), {"faults=planner_infeasible:at=3:cycles=8"}, 1);
    FlightLog log;
    (void)flyMission(m, lockstep(), &log);
    const auto no_policy = std::find_if(log.events.begin(), log.events.end(),
                                        [](const core::Event& e) { return e.kind == EventKind::kNoPolicy; });
    ASSERT_NE(no_policy, log.events.end());
    EXPECT_GT(no_policy->t_ns, 3000 * kNsPerMs);
    EXPECT_LT(no_policy->t_ns, 4600 * kNsPerMs);
    const bool held = std::any_of(log.commands.begin(), log.commands.end(), [&](const CommandMsg& c) {
      return c.holding && c.header.t_publish_ns > no_policy->t_ns;
    });
    EXPECT_TRUE(held);
  }
}

TEST(FaultFlight, ASimStallIsAnExactVirtualOverrunOfTheSimTask) {
  const Mission m = loadMission(hallway(), {}, 1);
  RunArgs args = lockstep();
  args.faults = {core::parseFault("sim_stall:at=3:ms=100")};
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);

  // The sim's release at 3 s took 100 ms: one miss 90 ms late, the 9 releases after it skipped.
  const auto sim = std::find_if(s.tasks.begin(), s.tasks.end(), [](const auto& t) { return t.name == "sim"; });
  ASSERT_NE(sim, s.tasks.end());
  EXPECT_EQ(sim->deadline_misses, 1U);
  EXPECT_EQ(sim->overruns, 9U);
  bool miss = false, overrun = false;
  for (const auto& e : log.events) {
    if (e.taskName() != "sim") continue;
    if (e.kind == EventKind::kDeadlineMiss) miss = miss || (e.t_ns == 3000 * kNsPerMs && e.value == 90.0);
    if (e.kind == EventKind::kOverrun) overrun = overrun || (e.t_ns == 3000 * kNsPerMs && e.value == 9.0);
  }
  EXPECT_TRUE(miss);
  EXPECT_TRUE(overrun);
  // No truth between 3.0 and 3.1 s: the world was not sampled while the sim stalled.
  for (const auto& t : log.truth) {
    EXPECT_FALSE(t.header.t_sample_ns > 3000 * kNsPerMs && t.header.t_sample_ns < 3100 * kNsPerMs);
  }
  const auto ev = faultEvents(log);
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].kind, FaultKind::kSimStall);
  EXPECT_EQ(ev[0].t_ns, 3000 * kNsPerMs);
  EXPECT_EQ(ev[1].t_ns, 3100 * kNsPerMs);
}

TEST(FaultFlight, IMUFaultsAndLateFramesOnTheUkfAreRecordedAndSurvived) {
  const Mission m = loadMission(hallway(), {"estimator=ukf"}, 1);
  RunArgs args = lockstep();
  for (const char* f : {"imu_spike:at=3:accel=20:gyro=2", "imu_bias_step:at=5:accel=0.3:gyro=0.03",
                        "frame_delay:at=7:for=1:ms=150"}) {
    args.faults.push_back(core::parseFault(f));
  }
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_EQ(s.divergences, 0U);
  const auto ev = faultEvents(log);
  ASSERT_EQ(ev.size(), 6U);
  auto at = [&](FaultKind k, FaultPhase p) {
    for (const auto& e : ev) {
      if (e.kind == k && e.phase == p) return e.t_ns;
    }
    return TimeNs{-1};
  };
  EXPECT_EQ(at(FaultKind::kImuSpike, FaultPhase::kStart), 3000 * kNsPerMs);
  EXPECT_EQ(at(FaultKind::kImuSpike, FaultPhase::kEnd), 3010 * kNsPerMs);
  EXPECT_EQ(at(FaultKind::kImuBiasStep, FaultPhase::kStart), 5000 * kNsPerMs);
  EXPECT_EQ(at(FaultKind::kImuBiasStep, FaultPhase::kEnd), core::secondsToNs(s.flight_time_s));  // lasts to the end
  EXPECT_EQ(at(FaultKind::kFrameDelay, FaultPhase::kStart), 7000 * kNsPerMs);
  EXPECT_EQ(at(FaultKind::kFrameDelay, FaultPhase::kEnd), 8000 * kNsPerMs);
}

TEST(FaultFlight, AHalfSecondLidarDropoutOnTheLidarMapIsSurvived) {
  const Mission m =
      loadMission(hallway(), {"map=observed", "planner.horizon=frontier_midpoint", "faults=lidar_dropout:at=1.5:for=0.5"}, 1);
  FlightLog log;
  const RunSummary s = flyMission(m, lockstep(), &log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  const auto ev = faultEvents(log);
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].kind, FaultKind::kLidarDropout);
  EXPECT_EQ(ev[0].t_ns, 1500 * kNsPerMs);
  EXPECT_EQ(ev[1].t_ns, 2000 * kNsPerMs);
}

TEST(FaultFlight, TheFaultsKeyIsValidatedNamingItsEntry) {
  const std::string h = hallway();
  EXPECT_TRUE(loadMission(h, {}).faults.empty());
  EXPECT_TRUE(loadMission(h, {"faults=none"}).faults.empty());
  EXPECT_TRUE(loadMission(h, {"faults=[]"}).faults.empty());
  const Mission two = loadMission(h, {"faults=camera_blackout:at=8:for=1; imu_spike:at=9:accel=20:gyro=2"});
  ASSERT_EQ(two.faults.size(), 2U);
  EXPECT_EQ(two.faults[1].kind, FaultKind::kImuSpike);
  EXPECT_EQ(loadMission(h, {"faults=[camera_blackout:at=8:for=1, sim_stall:at=9:ms=50]"}).faults.size(), 2U);

  EXPECT_EQ(errorOf([&] { (void)loadMission(h, {"faults=camera_blackout:at=8"}); }),
            "--set faults: 'camera_blackout:at=8': missing for=S (expected camera_blackout:at=T:for=S)");
  EXPECT_EQ(errorOf([&] { (void)loadMission(h, {"faults=camera_blackout:at=8:for=1;"}); }),
            "--set faults: entry 2 is empty");
  EXPECT_EQ(errorOf([&] { (void)loadMission(h, {"faults=[[1, 2]]"}); }),
            "--set faults: every entry must be a string such as camera_blackout:at=8:for=1");
  EXPECT_EQ(errorOf([&] { (void)loadMission(h, {"time_limit_s=20", "faults=sim_stall:at=25:ms=50"}); }),
            "--set faults: 'sim_stall:at=25:ms=50': at is not before the mission's time limit (20 s)");

  // In a mission file the error names the file.
  const fs::path dir = freshDir("fault_mission_key");
  std::string text = readFile(h);
  const auto world = text.find("world: ");
  text.replace(world, text.find('\n', world) - world, "world: " + (test::sourceDir() / "config/worlds/hallway.yaml").string());
  const auto airframe = text.find("airframe: ");
  text.replace(airframe, text.find('\n', airframe) - airframe,
               "airframe: " + (test::sourceDir() / "config/airframes/edge540.yaml").string());
  std::ofstream(dir / "m.yaml") << text << "faults: [\"lidar_dropout:at=2:for=1\", \"imu_spike:at=2:accel=1\"]\n";
  EXPECT_EQ(loadMission(dir / "m.yaml", {"faults=none"}).faults.size(), 0U);
  EXPECT_EQ(errorOf([&] { (void)loadMission(dir / "m.yaml", {}); }),
            (dir / "m.yaml").string() +
                ": faults: 'imu_spike:at=2:accel=1': missing gyro=G (expected imu_spike:at=T:accel=A:gyro=G)");
}

TEST(FaultFlight, ACampaignSweepsFaultsWithVary) {
  const fs::path out = freshDir("fault_campaign");
  const auto r = test::runExe("campaign " + hallway() + " --runs 1 --seed 2 --set time_limit_s=2 --vary " +
                              "'faults=none,imu_spike:at=1:accel=5:gyro=1;lidar_dropout:at=1:for=0.5' --out " +
                              out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(out / "faults-none" / "seed_2" / "summary.json"));
  const fs::path run = out / "faults-imu_spike_at_1_accel_5_gyro_1_lidar_dropout_at_1_for_0.5" / "seed_2";
  ASSERT_TRUE(fs::exists(run / "summary.json")) << r.out;
  EXPECT_EQ(nlohmann::json::parse(readFile(run / "run.json")).at("faults"),
            nlohmann::json::array({"imu_spike:at=1:accel=5:gyro=1", "lidar_dropout:at=1:for=0.5"}));
  std::vector<std::string> started;
  for (const auto& e : eventLines(run / "events.jsonl")) {
    if (e.at("kind") == "fault" && e.at("phase") == "start") started.push_back(e.at("fault"));
  }
  EXPECT_EQ(started, (std::vector<std::string>{"imu_spike", "lidar_dropout"}));
  // A bad value in the list fails the campaign before anything flies, naming --vary.
  const auto bad = test::runExe("campaign " + hallway() + " --runs 1 --vary faults=none,imu_spike:at=1 --out " +
                                (out / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--vary faults: 'imu_spike:at=1': missing accel=A"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(out / "bad" / "faults-none"));
}

}  // namespace
}  // namespace aerobat::apps
