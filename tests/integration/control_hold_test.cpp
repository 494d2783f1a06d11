// The level-flight hold (control/level_flight_hold.hpp) on the mission's airframe: the LQR
// about trim recovers a perturbed entry and flies the straight, level line of its heading; the
// surface-servo fallback alone does not hold the line. And the control task's hand-over
// between policies that arrive before their start, through its typed ports.
#include <cmath>
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/control_task.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/stack.hpp"
#include "aerobat/control/level_flight_hold.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/integrator.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;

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
  const model::FixedWingDynamics dynamics(m.airframe);
  core::StateVector x = m.trim.x;
  x.segment<3>(core::sx::kPos) = Eigen::Vector3d(5.0, -3.0, 1.5);
  x[core::sx::kEuler + 2] = yaw;
  const core::StateVector x_line = x;  // the line the hold should fly: entry position, heading
  x += perturbation;  // a gust right after the hold began on the line
  const core::TimeNs dt = core::secondsToNs(0.01);
  for (core::TimeNs t = 0; t < core::secondsToNs(seconds); t += dt) {
    const core::InputVector u = command(t, x_line, x);
    x = model::enforceStateLimits(m.airframe, model::rk4Step(dynamics, x, model::clampInput(m.airframe, u), 0.01, 4));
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

/// The hold for the mission's airframe, as the wiring table builds it.
control::LevelFlightHold holdFor(const Mission& m) { return levelFlightHold(m); }

TEST(LevelFlightHold, LqrRecoversAPerturbedEntryOnEveryHeading) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  const control::LevelFlightHold hold = holdFor(m);
  ASSERT_TRUE(hold.hasLqr());
  core::StateVector p = core::StateVector::Zero();
  p[core::sx::kEuler] = 0.15;      // roll
  p[core::sx::kEuler + 2] = 0.1;   // heading off the line
  p[core::sx::kPos + 2] = -0.2;    // low
  p[core::sx::kVel + 1] = 0.3;     // sideslip
  for (double yaw : {0.0, 1.3, -2.5, 3.1}) {
    const HoldResult r = flyHold(m, yaw, p, 6.0, [&](core::TimeNs t, const core::StateVector& x0, const core::StateVector& x) {
      return hold.command(t, 0, x0, x);
    });
    // Gust: 0.2 m low, 0.1 rad heading error (0.6 m lateral drift per second), rolled, slipping.
    EXPECT_LT(r.cross_track_m, 0.3) << "yaw " << yaw;
    EXPECT_LT(r.altitude_error_m, 0.1) << "yaw " << yaw;
    EXPECT_LT(r.heading_error_rad, 0.05) << "yaw " << yaw;
    EXPECT_LT(r.roll_rad, 0.05) << "yaw " << yaw;
    EXPECT_NEAR(r.speed_mps, m.start.speed_mps, 0.3) << "yaw " << yaw;
  }
}

TEST(LevelFlightHold, TheServoFallbackAloneDriftsOffTheLine) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  const control::LevelFlightHold hold = holdFor(m);
  core::StateVector p = core::StateVector::Zero();
  p[core::sx::kEuler] = 0.15;
  p[core::sx::kEuler + 2] = 0.1;
  const HoldResult fallback = flyHold(m, 0.0, p, 6.0, [&](core::TimeNs, const core::StateVector&, const core::StateVector& x) {
    return hold.servoCommand(x);
  });
  // Nothing corrects heading or position: this is why the hold is an LQR.
  EXPECT_GT(fallback.cross_track_m, 1.0);
}

TEST(LevelFlightHold, TurningHoldKeepsTheEntryYawRateForHoldTurnSThenFliesStraight) {
  const Mission level = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  const Mission turning = loadMission(sourceDir() / "config/missions/hallway.yaml", {"control.hold_turn_s=1.0"});
  EXPECT_DOUBLE_EQ(level.hold_turn_s, 0.0);
  EXPECT_DOUBLE_EQ(turning.hold_turn_s, 1.0);
  const control::LevelFlightHold level_hold = holdFor(level);
  const control::LevelFlightHold turn_hold = holdFor(turning);
  const model::FixedWingDynamics dynamics(turning.airframe);
  // Entry: trim, yawing left at 0.8 rad/s (a policy that ran out in a left corner).
  core::StateVector x0 = turning.trim.x;
  x0.segment<3>(core::sx::kPos) = Eigen::Vector3d(5.0, -3.0, 1.5);
  x0[core::sx::kEuler] = 0.0;      // wings level, no pitch rate: the yaw rate is r / cos(theta)
  x0[core::sx::kOmega + 1] = 0.0;
  x0[core::sx::kOmega + 2] = 0.8;
  EXPECT_DOUBLE_EQ(level_hold.entryTurnRate(x0), 0.0);
  EXPECT_NEAR(turn_hold.entryTurnRate(x0), 0.8 / std::cos(x0[core::sx::kEuler + 1]), 1e-9);
  core::StateVector spin = x0;
  spin[core::sx::kOmega + 2] = 50.0;  // bounded by trim speed / minimum turn radius (≈ 5 rad/s)
  EXPECT_GT(turn_hold.entryTurnRate(spin), 1.0);
  EXPECT_LT(turn_hold.entryTurnRate(spin), 10.0);
  const auto fly = [&](const control::LevelFlightHold& hold, double seconds) {
    core::StateVector x = x0;
    const core::TimeNs dt = core::secondsToNs(0.01);
    for (core::TimeNs t = 0; t < core::secondsToNs(seconds); t += dt) {
      const core::InputVector u = hold.command(t, 0, x0, x, hold.entryTurnRate(x0));
      x = model::enforceStateLimits(turning.airframe,
                                    model::rk4Step(dynamics, x, model::clampInput(turning.airframe, u), 0.01, 4));
    }
    return x;
  };
  // After 4 s the turning hold flies straight on the heading about 0.8 rad left of the entry's;
  // the level hold has come back to the entry heading.
  const core::StateVector xt = fly(turn_hold, 4.0);
  const core::StateVector xl = fly(level_hold, 4.0);
  EXPECT_NEAR(core::wrapAngle(xt[core::sx::kEuler + 2] - turn_hold.entryTurnRate(x0)), 0.0, 0.1);
  EXPECT_NEAR(core::wrapAngle(xl[core::sx::kEuler + 2]), 0.0, 0.1);
  EXPECT_LT(std::abs(xt[core::sx::kEuler]), 0.1);  // level again
  EXPECT_NEAR(xt[core::sx::kPos + 2], 1.5, 0.2);
  // Turning left moves the vehicle to the left of the entry line (+y at yaw 0).
  EXPECT_GT(xt[core::sx::kPos + 1] - xl[core::sx::kPos + 1], 1.0);
}

TEST(LevelFlightHold, TurnToTheExitHeadingGoesTheShorterWayThenFliesStraight) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {"planner.exit_clear_m=5"});
  const Mission off = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  EXPECT_DOUBLE_EQ(m.nmpc.exit.clear_m, 5.0);
  EXPECT_DOUBLE_EQ(off.nmpc.exit.clear_m, 0.0);  // off by default: the hold as before, no turn rate
  EXPECT_DOUBLE_EQ(holdFor(off).options().max_turn_rate, 0.0);
  EXPECT_DOUBLE_EQ(holdFor(off).turnTo(m.trim.x, 1.0).rate, 0.0);
  const control::LevelFlightHold hold = holdFor(m);
  ASSERT_TRUE(hold.hasLqr());
  ASSERT_GT(hold.options().max_turn_rate, 0.5);
  core::StateVector x0 = m.trim.x;
  x0.segment<3>(core::sx::kPos) = Eigen::Vector3d(5.0, -3.0, 1.5);
  x0[core::sx::kEuler + 2] = 0.0;
  const control::HoldTurn left = hold.turnTo(x0, 1.0);
  EXPECT_DOUBLE_EQ(left.rate, hold.options().max_turn_rate);
  EXPECT_NEAR(left.duration_s * left.rate, 1.0, 1e-12);
  core::StateVector across = x0;
  across[core::sx::kEuler + 2] = 3.0;
  const control::HoldTurn short_way = hold.turnTo(across, -3.0);  // +0.28 rad through ±π
  EXPECT_GT(short_way.rate, 0.0);
  EXPECT_NEAR(short_way.duration_s * short_way.rate, 2.0 * 3.14159265358979 - 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(hold.turnTo(x0, std::nan("")).rate, 0.0);
  EXPECT_DOUBLE_EQ(hold.turnTo(x0, 0.0).rate, 0.0);

  const model::FixedWingDynamics dynamics(m.airframe);
  core::StateVector x = x0;
  const core::TimeNs dt = core::secondsToNs(0.01);
  for (core::TimeNs t = 0; t < core::secondsToNs(4.0); t += dt) {
    const core::InputVector u = hold.command(t, 0, x0, x, left);
    x = model::enforceStateLimits(m.airframe, model::rk4Step(dynamics, x, model::clampInput(m.airframe, u), 0.01, 4));
  }
  EXPECT_NEAR(core::wrapAngle(x[core::sx::kEuler + 2] - 1.0), 0.0, 0.1);
  EXPECT_LT(std::abs(x[core::sx::kEuler]), 0.1);
  EXPECT_NEAR(x[core::sx::kPos + 2], 1.5, 0.2);
  EXPECT_GT(x[core::sx::kPos + 1] - x0[core::sx::kPos + 1], 1.0);  // left of the entry line
}

/// A constant-input policy over [t_start, t_start + 1 s] tagged with `seq`.
PolicyPtr constantPolicy(std::uint64_t seq, core::TimeNs t_start_ns) {
  auto p = std::make_shared<control::TvlqrPolicy>();
  p->seq = seq;
  p->nominal.t_start_ns = t_start_ns;
  p->nominal.h_s = 0.25;
  for (int k = 0; k <= 4; ++k) {
    p->nominal.x.push_back(core::StateVector::Zero());
    p->nominal.xdot.push_back(core::StateVector::Zero());
    core::InputVector u;
    u << 0.0, 0.0, 0.0, 0.1 * static_cast<double>(seq);
    p->nominal.u.push_back(u);
  }
  p->t_gain_start_ns = t_start_ns;
  p->gain_dt_s = 1.0;
  p->gains = {control::GainMatrix::Zero(), control::GainMatrix::Zero()};
  return p;
}

/// A control task on its own channels, wired as the stack wires it, with the vehicle at trim.
struct ControlRig {
  std::unique_ptr<Channels> ch = std::make_unique<Channels>();
  Wiring w;
  std::unique_ptr<ControlTask> control;
  ControlRig(const Mission& m, std::shared_ptr<const control::LevelFlightHold> hold) {
    w.task(m.task("control"));
    control = std::make_unique<ControlTask>(m.task("control"),
                                            ControlTask::Options{.input_limits = m.input_limits, .hold = std::move(hold)},
                                            ControlTask::Ports{.estimate = w.reader(ch->estimate_to_control, "control"),
                                                               .policy = w.reader(ch->policy, "control"),
                                                               .command = w.writer(ch->command, "control"),
                                                               .log = w.writer(ch->command_log, "control"),
                                                               .events = w.writer(ch->control_events, "control")});
    EstimateMsg est;
    est.valid = true;
    est.x = m.trim.x;
    ch->estimate_to_control.box.write(est);
  }
};

TEST(ControlTask, APolicyArrivingBeforeThePreviousOneStartedDoesNotDisplaceIt) {
  // Real-time timing: each plan is published milliseconds after its 5 Hz release, starting at
  // release + latency rounded up to the previous plan's knots, i.e. after the next plan has
  // arrived (docs/benchmarks.md, timing in the test harness).
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {});
  ControlRig rig(m, std::make_shared<const control::LevelFlightHold>(holdFor(m)));
  ControlTask& control = *rig.control;
  Channels* ch = rig.ch.get();
  const auto ms = [](double v) { return static_cast<core::TimeNs>(v * 1e6); };
  auto stepAt = [&](double t_ms) {
    control.step(ms(t_ms));
    control.commit(ms(t_ms));
    CommandMsg c;
    EXPECT_TRUE(ch->command.box.tryRead(c));
    return c;
  };
  ch->policy.box.write(constantPolicy(1, ms(0)));
  EXPECT_EQ(stepAt(0).policy_seq, 1U);
  ch->policy.box.write(constantPolicy(2, ms(300)));  // plan 2: arrives at 7 ms, starts at 300 ms
  EXPECT_EQ(stepAt(10).policy_seq, 1U);
  ch->policy.box.write(constantPolicy(3, ms(500)));  // plan 3: arrives at 207 ms, starts at 500 ms
  EXPECT_EQ(stepAt(210).policy_seq, 1U);
  EXPECT_EQ(stepAt(300).policy_seq, 2U);  // plan 2 took over at its start, not displaced by 3
  ch->policy.box.write(constantPolicy(4, ms(700)));
  EXPECT_EQ(stepAt(410).policy_seq, 2U);
  const CommandMsg at3 = stepAt(500);
  EXPECT_EQ(at3.policy_seq, 3U);
  EXPECT_NEAR(at3.u[core::su::kThrottle], 0.3, 1e-12);
  // Plans stop arriving: 4 runs to its end, then the hold takes over.
  EXPECT_EQ(stepAt(1600).policy_seq, 4U);
  const CommandMsg held = stepAt(1800);
  EXPECT_TRUE(held.holding);
  EXPECT_EQ(held.policy_seq, 0U);
}

TEST(ControlTask, AHoldAfterAPolicyWithAnExitHeadingTurnsToIt) {
  const Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {"planner.exit_clear_m=5"});
  const auto hold = std::make_shared<const control::LevelFlightHold>(holdFor(m));
  // The hold's command 0.3 s after policy 1 ran out, for a policy with or without an exit heading.
  const auto heldCommand = [&](double exit_heading) {
    ControlRig rig(m, hold);
    ControlTask& control = *rig.control;
    Channels* ch = rig.ch.get();
    auto p = std::const_pointer_cast<control::TvlqrPolicy>(constantPolicy(1, 0));
    p->exit_heading_rad = exit_heading;
    ch->policy.box.write(p);
    control.step(0);
    control.commit(0);
    // Policy 1 covers [0, 1 s]; the hold begins at 1.5 s on the vehicle's state (the reference
    // starts there whatever the turn), and 0.3 s later its reference has turned or not.
    CommandMsg c;
    for (const double t_s : {1.5, 1.8}) {
      control.step(core::secondsToNs(t_s));
      control.commit(core::secondsToNs(t_s));
      EXPECT_TRUE(ch->command.box.tryRead(c));
      EXPECT_TRUE(c.holding);
    }
    return c.u;
  };
  const core::InputVector straight = heldCommand(std::nan(""));
  const core::InputVector turning = heldCommand(1.2);
  EXPECT_GT((turning - straight).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(heldCommand(m.trim.x[core::sx::kEuler + 2]), straight);  // already on it
}

}  // namespace
}  // namespace aerobat::apps
