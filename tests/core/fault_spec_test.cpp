// The fault grammar of `--inject` and the mission's `faults:` (core/fault_spec.hpp): every
// kind, keys in any order, canonical spelling, and one-line errors naming the entry.
#include "aerobat/core/fault_spec.hpp"

#include <functional>

#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"
#include "aerobat/core/event.hpp"

namespace aerobat::core {
namespace {

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultSpec, ParsesEveryKindWithItsUnits) {
  const FaultSpec cb = parseFault("camera_blackout:at=8:for=1.5");
  EXPECT_EQ(cb.kind, FaultKind::kCameraBlackout);
  EXPECT_EQ(cb.at_ns, 8 * kNsPerSec);
  EXPECT_EQ(cb.for_ns, 1'500 * kNsPerMs);
  EXPECT_EQ(cb.endNs(), 9'500 * kNsPerMs);

  const FaultSpec spike = parseFault("imu_spike:at=3:accel=20:gyro=-2");
  EXPECT_EQ(spike.kind, FaultKind::kImuSpike);
  EXPECT_DOUBLE_EQ(spike.accel_mps2, 20.0);
  EXPECT_DOUBLE_EQ(spike.gyro_rad_s, -2.0);
  EXPECT_EQ(parseFault("imu_bias_step:at=3:accel=0.3:gyro=0.03").kind, FaultKind::kImuBiasStep);

  const FaultSpec delay = parseFault("frame_delay:at=2:for=1:ms=150");
  EXPECT_EQ(delay.kind, FaultKind::kFrameDelay);
  EXPECT_EQ(delay.delay_ns, 150 * kNsPerMs);
  EXPECT_EQ(parseFault("lidar_dropout:at=0:for=2").for_ns, 2 * kNsPerSec);
  const FaultSpec pinf = parseFault("planner_infeasible:at=4:cycles=5");
  EXPECT_EQ(pinf.kind, FaultKind::kPlannerInfeasible);
  EXPECT_EQ(pinf.cycles, 5);
  const FaultSpec stall = parseFault("sim_stall:at=10:ms=0.5");
  EXPECT_EQ(stall.kind, FaultKind::kSimStall);
  EXPECT_EQ(stall.delay_ns, 500'000);
}

TEST(FaultSpec, KeysComeInAnyOrderAndTheTextIsCanonical) {
  const FaultSpec f = parseFault("frame_delay:ms=150:for=1:at=2.25");
  EXPECT_EQ(f.text(), "frame_delay:at=2.25:for=1:ms=150");
  EXPECT_EQ(parseFault(f.text()).text(), f.text());
  EXPECT_EQ(parseFault("imu_spike:gyro=2:accel=20:at=10").text(), "imu_spike:at=10:accel=20:gyro=2");
  EXPECT_EQ(parseFault("planner_infeasible:at=4:cycles=5").text(), "planner_infeasible:at=4:cycles=5");
  EXPECT_EQ(parseFault("sim_stall:at=10:ms=300").text(), "sim_stall:at=10:ms=300");
}

TEST(FaultSpec, ErrorsNameTheEntryAndTheGrammar) {
  EXPECT_EQ(errorOf([] { (void)parseFault("crash:at=1"); }),
            "'crash:at=1': unknown fault 'crash' (allowed: camera_blackout, imu_spike, imu_bias_step, frame_delay, "
            "lidar_dropout, planner_infeasible, sim_stall)");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=8"); }),
            "'camera_blackout:at=8': missing for=S (expected camera_blackout:at=T:for=S)");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=8:for=1:ms=3"); }),
            "'camera_blackout:at=8:for=1:ms=3': 'ms' is not a key of camera_blackout (expected "
            "camera_blackout:at=T:for=S)");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=8:for"); }),
            "'camera_blackout:at=8:for': 'for' is not key=value (expected camera_blackout:at=T:for=S)");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=8:at=9:for=1"); }),
            "'camera_blackout:at=8:at=9:for=1': at is given twice (expected camera_blackout:at=T:for=S)");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=soon:for=1"); }),
            "'camera_blackout:at=soon:for=1': at='soon' is not a finite number");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=nan:for=1"); }),
            "'camera_blackout:at=nan:for=1': at='nan' is not a finite number");
  EXPECT_EQ(errorOf([] { (void)parseFault("camera_blackout:at=-1:for=1"); }),
            "'camera_blackout:at=-1:for=1': at=-1 is out of range (allowed: 0 to 3600)");
  EXPECT_EQ(errorOf([] { (void)parseFault("lidar_dropout:at=1:for=0"); }),
            "'lidar_dropout:at=1:for=0': for=0 is out of range (allowed: more than 0 to 3600)");
  EXPECT_EQ(errorOf([] { (void)parseFault("sim_stall:at=1:ms=20000"); }),
            "'sim_stall:at=1:ms=20000': ms=20000 is out of range (allowed: more than 0 to 10000)");
  EXPECT_EQ(errorOf([] { (void)parseFault("planner_infeasible:at=1:cycles=2.5"); }),
            "'planner_infeasible:at=1:cycles=2.5': cycles='2.5' is not an integer");
  EXPECT_EQ(errorOf([] { (void)parseFault("planner_infeasible:at=1:cycles=0"); }),
            "'planner_infeasible:at=1:cycles=0': cycles=0 is out of range (allowed: 1 to 100000)");
  EXPECT_EQ(errorOf([] { (void)parseFault("imu_spike:at=1:accel=2000:gyro=1"); }),
            "'imu_spike:at=1:accel=2000:gyro=1': accel=2000 is out of range (allowed: -1000 to 1000)");
  EXPECT_EQ(errorOf([] { (void)parseFault(""); }),
            "'': unknown fault '' (allowed: camera_blackout, imu_spike, imu_bias_step, frame_delay, lidar_dropout, "
            "planner_infeasible, sim_stall)");
}

TEST(FaultSpec, EveryKindHasAGrammarAndAName) {
  for (const auto& n : kFaultKindNames) {
    EXPECT_EQ(faultGrammar(n.value).rfind(n.name, 0), 0U);
    EXPECT_NE(faultGrammar(n.value).find(":at=T"), std::string::npos);
    EXPECT_EQ(name(n.value), std::string_view(n.name));
  }
  EXPECT_EQ(name(FaultPhase::kStart), "start");
  EXPECT_EQ(name(FaultPhase::kEnd), "end");
  EXPECT_EQ(std::string(eventKindName(EventKind::kFault)), "fault");
}

}  // namespace
}  // namespace aerobat::core
