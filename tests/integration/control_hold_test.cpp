// The control task's level-flight hold (no policy): the LQR about trim recovers a perturbed
// entry and flies the straight, level line of its heading; the surface-servo fallback alone
// does not hold the line.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/control_task.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/sim/fixed_wing_dynamics.hpp"
#include "aerobat/sim/integrator.hpp"

namespace aerobat::apps {
namespace {

std::filesystem::path sourceDir() {
  const char* d = std::getenv("AEROBAT_SOURCE_DIR");
  return d ? std::filesystem::path(d) : std::filesystem::current_path();
}

struct HoldResult {
  double cross_track_m = 0.0;  ///< lateral distance from the entry line at the end
  double altitude_error_m = 0.0;
  double heading_error_rad = 0.0;
  double roll_rad = 0.0;
  double speed_mps = 0.0;
};

/// Fly `seconds` at 100 Hz on the hold alone, from trim with the given entry perturbation.
template <typename CommandFn>
HoldResult flyHold(const Mission& m, double yaw, const core::StateVector& perturbation, double seconds, CommandFn command) {
  const sim::FixedWingDynamics dynamics(m.airframe);
  core::StateVector x = m.trim.x;
  x.segment<3>(core::sx::kPos) = Eigen::Vector3d(5.0, -3.0, 1.5);
  x[core::sx::kEuler + 2] = yaw;
  const core::StateVector x_line = x;  // the line the hold should fly: entry position, heading
  x += perturbation;  // a gust right after the hold began on the line
  const core::TimeNs dt = core::secondsToNs(0.01);
  for (core::TimeNs t = 0; t < core::secondsToNs(seconds); t += dt) {
    const core::InputVector u = command(t, x_line, x);
    x = sim::enforceStateLimits(m.airframe, sim::rk4Step(dynamics, x, sim::clampInput(m.airframe, u), 0.01, 4));
  }
  HoldResult r;
  const Eigen::Vector3d d = x.segment<3>(core::sx::kPos) - x_line.segment<3>(core::sx::kPos);
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  r.cross_track_m = std::abs(d.dot(left));
  r.altitude_error_m = std::abs(d.z());
  r.heading_error_rad = std::abs(core::wrapAngle(x[core::sx::kEuler + 2] - yaw));
  r.roll_rad = std::abs(x[core::sx::kEuler]);
  r.speed_mps = x.segment<3>(core::sx::kVel).norm();
  return r;
}

TEST(ControlHold, LqrRecoversAPerturbedEntryOnEveryHeading) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  auto channels = std::make_unique<Channels>();
  const ControlTask control(m, *channels);
  ASSERT_TRUE(control.hasLqrHold());
  core::StateVector p = core::StateVector::Zero();
  p[core::sx::kEuler] = 0.15;      // roll
  p[core::sx::kEuler + 2] = 0.1;   // heading off the line
  p[core::sx::kPos + 2] = -0.2;    // low
  p[core::sx::kVel + 1] = 0.3;     // sideslip
  for (double yaw : {0.0, 1.3, -2.5, 3.1}) {
    const HoldResult r = flyHold(m, yaw, p, 6.0, [&](core::TimeNs t, const core::StateVector& x0, const core::StateVector& x) {
      return control.levelHoldCommand(t, 0, x0, x);
    });
    // Gust: 0.2 m low, 0.1 rad heading error (0.6 m lateral drift per second), rolled, slipping.
    EXPECT_LT(r.cross_track_m, 0.3) << "yaw " << yaw;
    EXPECT_LT(r.altitude_error_m, 0.1) << "yaw " << yaw;
    EXPECT_LT(r.heading_error_rad, 0.05) << "yaw " << yaw;
    EXPECT_LT(r.roll_rad, 0.05) << "yaw " << yaw;
    EXPECT_NEAR(r.speed_mps, m.start.speed_mps, 0.3) << "yaw " << yaw;
  }
}

TEST(ControlHold, TheServoFallbackAloneDriftsOffTheLine) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  core::StateVector p = core::StateVector::Zero();
  p[core::sx::kEuler] = 0.15;
  p[core::sx::kEuler + 2] = 0.1;
  const HoldResult fallback = flyHold(m, 0.0, p, 6.0, [&](core::TimeNs, const core::StateVector&, const core::StateVector& x) {
    return ControlTask::holdCommand(m.trim, x, m.input_limits);
  });
  // Nothing corrects heading or position: this is why the hold is an LQR.
  EXPECT_GT(fallback.cross_track_m, 1.0);
}

}  // namespace
}  // namespace aerobat::apps
