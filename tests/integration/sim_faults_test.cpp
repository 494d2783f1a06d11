// The faults that act in the sim task (sim_faults.hpp), observed at its outputs: a faulty sim
// and a clean twin (same mission and seed, no commands: the same flight) step side by side, and
// every sensor sample of the faulty one must equal the twin's but where and how the fault says.
// Also PlannerFaults' counting of discarded planning cycles.
#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/planner_faults.hpp"
#include "aerobat/apps/sim_task.hpp"
#include "aerobat/apps/stack.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using core::FaultKind;
using core::FaultPhase;
using core::kNsPerMs;
using core::TimeNs;

constexpr TimeNs kPeriodNs = 10 * kNsPerMs;  // the sim's 100 Hz

Mission straightMission() {
  return loadMission(test::sourceDir() / "config/missions/straight_features.yaml",
                     {"initial_perturbation.position_m=0", "initial_perturbation.orientation_rad=0"}, 3);
}

/// What one sim task delivered, with the run time it was delivered at (its commit).
struct Delivered {
  std::vector<core::ImuSample> imu;
  std::vector<core::LidarScan> scans;
  std::vector<std::pair<TimeNs, FramePtr>> frames;  ///< (delivered at, frame)
  std::vector<core::Event> events;
};

/// One sim task with every sensor connected, stepped by hand on its 100 Hz grid.
class SimHarness {
 public:
  SimHarness(const Mission& m, std::vector<core::FaultSpec> faults) {
    w_.task(m.task("sim"));
    w_.task(m.task("estimation"));
    w_.task(m.task("mapping"));
    w_.task(m.task("telemetry"));
    SimTask::Options o = simOptions(m);  // as the stack builds it, with this test's faults
    o.faults = std::move(faults);
    sim_ = std::make_unique<SimTask>(m.task("sim"), std::move(o),
                                     SimTask::Ports{.command = w_.reader(ch_.command, "sim"),
                                                    .truth_to_estimation = w_.writer(ch_.truth_to_estimation, "sim"),
                                                    .truth_log = w_.writer(ch_.truth_log, "sim"),
                                                    .imu = w_.writer(ch_.imu, "sim"),
                                                    .lidar = w_.writer(ch_.lidar, "sim"),
                                                    .frames_to_estimation = w_.writer(ch_.frames_to_estimation, "sim"),
                                                    .frames_to_mapping = {},
                                                    .landmarks = {},
                                                    .events = w_.writer(ch_.sim_events, "sim")},
                                     [] {});
    imu_ = w_.reader(ch_.imu, "estimation");
    frames_ = w_.reader(ch_.frames_to_estimation, "estimation");
    lidar_ = w_.reader(ch_.lidar, "mapping");
    truth_ = w_.reader(ch_.truth_log, "telemetry");
    events_ = w_.reader(ch_.sim_events, "telemetry");
  }

  /// Release at `t_ns` (sensor outputs visible at the release, as in lockstep), then collect.
  void cycle(TimeNs t_ns) {
    sim_->step(t_ns);
    sim_->commit(t_ns);
    collect(t_ns);
  }
  void finish() {
    sim_->finish();
    collect(-1);
  }
  Delivered out;

 private:
  void collect(TimeNs t_ns) {
    for (auto* s = imu_.front(); s; s = imu_.front()) out.imu.push_back(*s), imu_.pop();
    for (auto* s = lidar_.front(); s; s = lidar_.front()) out.scans.push_back(*s), lidar_.pop();
    for (auto* f = frames_.front(); f; f = frames_.front()) out.frames.emplace_back(t_ns, *f), frames_.pop();
    for (auto* e = events_.front(); e; e = events_.front()) out.events.push_back(*e), events_.pop();
    truth_.drain();
  }
  Channels ch_;
  Wiring w_;
  std::unique_ptr<SimTask> sim_;
  middleware::QueueReader<core::ImuSample, 512> imu_;
  middleware::QueueReader<FramePtr, 8> frames_;
  middleware::QueueReader<core::LidarScan, 64> lidar_;
  middleware::QueueReader<TruthSample, 4096> truth_;
  EventReader events_;
};

/// Fly `faults` and a clean twin for 1.2 s.
std::pair<Delivered, Delivered> flyTwins(const std::vector<std::string>& faults) {
  const Mission m = straightMission();
  std::vector<core::FaultSpec> specs;
  for (const auto& f : faults) specs.push_back(core::parseFault(f));
  SimHarness faulty(m, specs), clean(m, {});
  for (TimeNs t = 0; t <= 1200 * kNsPerMs; t += kPeriodNs) {
    faulty.cycle(t);
    clean.cycle(t);
  }
  faulty.finish();
  clean.finish();
  return {faulty.out, clean.out};
}

/// The fault events as (kind, phase) -> run time.
std::map<std::pair<FaultKind, FaultPhase>, TimeNs> faultEvents(const Delivered& d) {
  std::map<std::pair<FaultKind, FaultPhase>, TimeNs> out;
  for (const auto& e : d.events) {
    if (e.kind != core::EventKind::kFault) continue;
    EXPECT_EQ(e.taskName(), "sim");
    EXPECT_TRUE(out.emplace(std::pair{e.fault, e.fault_phase}, e.t_ns).second) << "reported twice";
  }
  return out;
}

bool allBlack(const core::StereoFrame& f) {
  auto zero = [](const core::ImageU8& img) {
    return !img.empty() && std::all_of(img.pixels.begin(), img.pixels.end(), [](std::uint8_t p) { return p == 0; });
  };
  return zero(f.left) && zero(f.right);
}

bool samePixels(const core::StereoFrame& a, const core::StereoFrame& b) {
  return a.left.pixels == b.left.pixels && a.right.pixels == b.right.pixels;
}

TEST(SimFaults, CameraBlackoutLidarDropoutAndImuSpikeActOnlyWhereAndAsTheySay) {
  const auto [faulty, clean] =
      flyTwins({"camera_blackout:at=0.5:for=0.3", "lidar_dropout:at=0.2:for=0.1", "imu_spike:at=0.905:accel=20:gyro=-2"});

  // camera_blackout: every frame sampled in [0.5, 0.8) s is black, delivered on time; the others
  // are the twin's.
  ASSERT_EQ(faulty.frames.size(), clean.frames.size());
  int black = 0;
  for (std::size_t i = 0; i < faulty.frames.size(); ++i) {
    const auto& [t_at, f] = faulty.frames[i];
    const TimeNs t = f->header.t_sample_ns;
    EXPECT_EQ(t_at, t);
    EXPECT_EQ(t, clean.frames[i].second->header.t_sample_ns);
    const bool in = t >= 500 * kNsPerMs && t < 800 * kNsPerMs;
    EXPECT_EQ(allBlack(*f), in) << "frame at " << t;
    if (!in) {
      EXPECT_TRUE(samePixels(*f, *clean.frames[i].second)) << "frame at " << t;
    }
    EXPECT_FALSE(allBlack(*clean.frames[i].second));
    black += in ? 1 : 0;
  }
  EXPECT_GE(black, 9);  // 0.3 s at 30 Hz

  // lidar_dropout: no scan sampled in [0.2, 0.3) s (10 at 100 Hz); the others are the twin's.
  std::vector<TimeNs> scans;
  for (const auto& s : faulty.scans) scans.push_back(s.header.t_sample_ns);
  EXPECT_EQ(faulty.scans.size() + 10, clean.scans.size());
  for (const auto& s : clean.scans) {
    const TimeNs t = s.header.t_sample_ns;
    const bool in = t >= 200 * kNsPerMs && t < 300 * kNsPerMs;
    EXPECT_EQ(std::count(scans.begin(), scans.end(), t), in ? 0 : 1) << "scan at " << t;
  }

  // imu_spike: exactly one sample (the first at or after 0.905 s: 0.91 s) carries +20 m/s² and
  // -2 rad/s on every axis.
  ASSERT_EQ(faulty.imu.size(), clean.imu.size());
  for (std::size_t i = 0; i < faulty.imu.size(); ++i) {
    const TimeNs t = faulty.imu[i].header.t_sample_ns;
    const bool spike = t == 910 * kNsPerMs;
    const Eigen::Vector3d da = faulty.imu[i].accel_B - clean.imu[i].accel_B;
    const Eigen::Vector3d dg = faulty.imu[i].gyro_B - clean.imu[i].gyro_B;
    EXPECT_LT((da - Eigen::Vector3d::Constant(spike ? 20.0 : 0.0)).norm(), 1e-9) << "accel at " << t;
    EXPECT_LT((dg - Eigen::Vector3d::Constant(spike ? -2.0 : 0.0)).norm(), 1e-9) << "gyro at " << t;
  }

  // Each fault's events: start at the first release at or after `at`, end at its end.
  const auto ev = faultEvents(faulty);
  EXPECT_EQ(ev.size(), 6U);
  EXPECT_EQ(ev.at({FaultKind::kCameraBlackout, FaultPhase::kStart}), 500 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kCameraBlackout, FaultPhase::kEnd}), 800 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kLidarDropout, FaultPhase::kStart}), 200 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kLidarDropout, FaultPhase::kEnd}), 300 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kImuSpike, FaultPhase::kStart}), 910 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kImuSpike, FaultPhase::kEnd}), 920 * kNsPerMs);
  EXPECT_TRUE(faultEvents(clean).empty());
}

TEST(SimFaults, FrameDelayHoldsFramesBackAndABiasStepLastsToTheEnd) {
  const auto [faulty, clean] = flyTwins({"frame_delay:at=0.4:for=0.3:ms=150", "imu_bias_step:at=0.3:accel=0.3:gyro=0.03"});

  // frame_delay: the frames sampled in [0.4, 0.7) s arrive at the first release 150 ms after
  // their sample time, the others on time; every frame arrives once, pixels untouched.
  ASSERT_EQ(faulty.frames.size(), clean.frames.size());
  std::map<TimeNs, TimeNs> arrival;
  std::map<TimeNs, FramePtr> by_time;
  for (const auto& [t_at, f] : faulty.frames) {
    arrival[f->header.t_sample_ns] = t_at;
    by_time[f->header.t_sample_ns] = f;
  }
  int delayed = 0;
  for (const auto& [t_at, f] : clean.frames) {
    const TimeNs t = f->header.t_sample_ns;
    ASSERT_EQ(arrival.count(t), 1U) << "frame at " << t;
    const bool in = t >= 400 * kNsPerMs && t < 700 * kNsPerMs;
    const TimeNs due = t + 150 * kNsPerMs;
    const TimeNs expected = in ? (due + kPeriodNs - 1) / kPeriodNs * kPeriodNs : t;
    EXPECT_EQ(arrival[t], expected) << "frame at " << t;
    EXPECT_TRUE(samePixels(*by_time[t], *f));
    delayed += in ? 1 : 0;
  }
  EXPECT_GE(delayed, 9);

  // imu_bias_step: every sample from 0.3 s on carries the bias, none before.
  ASSERT_EQ(faulty.imu.size(), clean.imu.size());
  for (std::size_t i = 0; i < faulty.imu.size(); ++i) {
    const TimeNs t = faulty.imu[i].header.t_sample_ns;
    const double a = t >= 300 * kNsPerMs ? 0.3 : 0.0, g = t >= 300 * kNsPerMs ? 0.03 : 0.0;
    EXPECT_LT((faulty.imu[i].accel_B - clean.imu[i].accel_B - Eigen::Vector3d::Constant(a)).norm(), 1e-9) << t;
    EXPECT_LT((faulty.imu[i].gyro_B - clean.imu[i].gyro_B - Eigen::Vector3d::Constant(g)).norm(), 1e-9) << t;
  }

  const auto ev = faultEvents(faulty);
  EXPECT_EQ(ev.at({FaultKind::kFrameDelay, FaultPhase::kStart}), 400 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kFrameDelay, FaultPhase::kEnd}), 700 * kNsPerMs);
  EXPECT_EQ(ev.at({FaultKind::kImuBiasStep, FaultPhase::kStart}), 300 * kNsPerMs);
  // Still active when the flight ends: ended by finish(), at the last release.
  EXPECT_EQ(ev.at({FaultKind::kImuBiasStep, FaultPhase::kEnd}), 1200 * kNsPerMs);
}

TEST(SimFaults, ReportsASimStallAtTheStalledReleaseAndTheNextOne) {
  SimFaults faults({core::parseFault("sim_stall:at=1:ms=300"), core::parseFault("planner_infeasible:at=0:cycles=1")});
  std::vector<std::tuple<FaultKind, FaultPhase, TimeNs>> seen;
  const SimFaults::Report report = [&](const core::FaultSpec& f, FaultPhase p, TimeNs t) {
    seen.emplace_back(f.kind, p, t);
  };
  for (TimeNs t : {990 * kNsPerMs, 1000 * kNsPerMs, 1300 * kNsPerMs, 1310 * kNsPerMs}) faults.advance(t, report);
  ASSERT_EQ(seen.size(), 2U);  // planner_infeasible is not the sim's
  EXPECT_EQ(seen[0], std::tuple(FaultKind::kSimStall, FaultPhase::kStart, 1000 * kNsPerMs));
  EXPECT_EQ(seen[1], std::tuple(FaultKind::kSimStall, FaultPhase::kEnd, 1300 * kNsPerMs));
}

TEST(PlannerFaults, DiscardsExactlyKPlanningCyclesFromTheFirstAtOrAfterT) {
  PlannerFaults faults({core::parseFault("planner_infeasible:at=1.1:cycles=3"), core::parseFault("camera_blackout:at=0:for=1")});
  std::vector<std::pair<FaultPhase, TimeNs>> seen;
  const PlannerFaults::Report report = [&](const core::FaultSpec& f, FaultPhase p, TimeNs t) {
    EXPECT_EQ(f.kind, FaultKind::kPlannerInfeasible);
    seen.emplace_back(p, t);
  };
  std::vector<bool> discarded;
  for (TimeNs t = 0; t <= 2000 * kNsPerMs; t += 200 * kNsPerMs) discarded.push_back(faults.discard(t, report));
  // Cycles at 0, 0.2, ... 2.0 s: those at 1.2, 1.4 and 1.6 s are discarded.
  const std::vector<bool> expected{false, false, false, false, false, false, true, true, true, false, false};
  EXPECT_EQ(discarded, expected);
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_EQ(seen[0], std::pair(FaultPhase::kStart, 1200 * kNsPerMs));
  EXPECT_EQ(seen[1], std::pair(FaultPhase::kEnd, 1800 * kNsPerMs));
}

TEST(PlannerFaults, AFaultStillDiscardingWhenTheFlightEndsIsEndedThen) {
  PlannerFaults faults({core::parseFault("planner_infeasible:at=0:cycles=10")});
  std::vector<std::pair<FaultPhase, TimeNs>> seen;
  const PlannerFaults::Report report = [&](const core::FaultSpec&, FaultPhase p, TimeNs t) { seen.emplace_back(p, t); };
  EXPECT_TRUE(faults.discard(0, report));
  EXPECT_TRUE(faults.discard(200 * kNsPerMs, report));
  faults.endAll(200 * kNsPerMs, report);
  faults.endAll(400 * kNsPerMs, report);  // once
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_EQ(seen[1], std::pair(FaultPhase::kEnd, 200 * kNsPerMs));
}

}  // namespace
}  // namespace aerobat::apps
