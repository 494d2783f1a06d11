#include "aerobat/model/trim.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "aerobat/core/rotation.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/integrator.hpp"

namespace aerobat::model {
namespace {

namespace sx = core::sx;

std::filesystem::path sourceDir() {
  if (const char* env = std::getenv("AEROBAT_SOURCE_DIR")) return env;
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

AirframeParams airframe(const std::string& name) {
  return loadAirframe(sourceDir() / "config/airframes" / (name + ".yaml"));
}

class TrimAtSpeed : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

TEST_P(TrimAtSpeed, FindsLevelFlightThatStaysLevel) {
  const auto& [name, speed] = GetParam();
  const AirframeParams a = airframe(name);
  const TrimResult t = trimLevelFlight(a, speed);
  ASSERT_TRUE(t.success) << t.message;
  EXPECT_LT(t.residual_norm, 1e-8);
  EXPECT_LT(t.pitch_rad, 0.0);  // nose up (z-up body axes: positive pitch is nose down)
  EXPECT_NEAR(t.angle_of_attack_rad, -t.pitch_rad, 1e-15);
  EXPECT_LT(t.angle_of_attack_rad, 0.8);  // front side of the flat-plate lift curve
  EXPECT_GT(t.throttle, 0.0);
  EXPECT_LT(t.throttle, 1.0);
  EXPECT_LT(std::abs(t.elevator_rad), a.limits.deflection_max_rad[1]);
  EXPECT_NEAR(t.thrust_N, t.x[sx::kThrust], 0.0);
  EXPECT_NEAR(t.throttle, t.u[core::su::kThrottle], 0.0);

  // World velocity horizontal, airspeed as asked, wings level, no rates.
  const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(t.x.segment<3>(sx::kEuler));
  const Eigen::Vector3d v_W = R_BtoW * t.x.segment<3>(sx::kVel);
  EXPECT_NEAR(v_W.x(), speed, 1e-12);
  EXPECT_NEAR(v_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(v_W.z(), 0.0, 1e-12);
  EXPECT_EQ(t.x[sx::kEuler + 0], 0.0);
  EXPECT_EQ(t.x.segment<3>(sx::kOmega).norm(), 0.0);

  // Open loop, 100 Hz RK4 for 5 s: stays level.
  const FixedWingDynamics dyn(a);
  core::StateVector x = t.x;
  for (int k = 0; k < 500; ++k) x = rk4Step(dyn, x, t.u, 0.01, 1);
  EXPECT_LT(std::abs(x[sx::kPos + 2] - t.x[sx::kPos + 2]), 0.1);
  EXPECT_LT(std::abs(x[sx::kPos + 1]), 0.1);
  EXPECT_NEAR(x[sx::kPos + 0], 5.0 * speed, 0.01 * 5.0 * speed);
  EXPECT_LT(std::abs(x[sx::kEuler + 1] - t.pitch_rad), 0.01);
  EXPECT_LT(std::abs(x[sx::kEuler + 0]), 0.01);
  EXPECT_LT(std::abs(x[sx::kEuler + 2]), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Airframes, TrimAtSpeed,
                         ::testing::Combine(::testing::Values("edge540", "mcfoamy"),
                                            ::testing::Values(5.0, 7.0)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" +
                                  std::to_string(static_cast<int>(std::get<1>(info.param))) + "mps";
                         });

/// Eigenvalues of the longitudinal linearisation (pitch, v_x, v_z, q) about a trim, controls held.
Eigen::Vector4cd longitudinalEigenvalues(const AirframeParams& a, const TrimResult& t) {
  using Jet = ceres::Jet<double, 16>;
  const FixedWingDynamics dyn(a);
  core::StateVec<Jet> xj;
  for (int i = 0; i < 16; ++i) xj[i] = Jet(t.x[i], i);
  const core::InputVec<Jet> uj = t.u.cast<Jet>();
  const core::StateVec<Jet> f = dyn.derivative<Jet>(xj, uj);
  const int lon[4] = {sx::kEuler + 1, sx::kVel + 0, sx::kVel + 2, sx::kOmega + 1};
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) A(i, j) = f[lon[i]].v[lon[j]];
  }
  return Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues();
}

TEST(Trim, Edge540IsLongitudinallyStableAtItsTrims) {
  // The derived geometry (c.g., tail arm) must give a positive static margin and damped
  // short-period and phugoid modes; the lateral spiral mode is unstable (flat wing, no dihedral).
  const AirframeParams a = airframe("edge540");
  for (const double v : {4.0, 5.0, 7.0, 10.0}) {
    const TrimResult t = trimLevelFlight(a, v);
    ASSERT_TRUE(t.success);
    const Eigen::Vector4cd ev = longitudinalEigenvalues(a, t);
    for (int i = 0; i < 4; ++i) EXPECT_LT(ev[i].real(), 0.0) << v << " m/s: " << ev.transpose();
  }
}

TEST(Trim, Edge540TrimsAcrossItsSpeedRange) {
  const AirframeParams a = airframe("edge540");
  double previous_alpha = 10.0;
  for (double v = a.limits.speed_min_mps; v <= a.limits.speed_max_mps + 1e-9; v += 1.0) {
    const TrimResult t = trimLevelFlight(a, v);
    ASSERT_TRUE(t.success) << v << " m/s: " << t.message;
    EXPECT_LT(t.angle_of_attack_rad, previous_alpha) << "angle of attack falls with speed";
    previous_alpha = t.angle_of_attack_rad;
  }
}

TEST(Trim, TrimmedStateIsAnEquilibriumAtAnyHeading) {
  const AirframeParams a = airframe("edge540");
  const TrimResult t = trimLevelFlight(a, 6.0);
  ASSERT_TRUE(t.success);
  const FixedWingDynamics dyn(a);
  const core::StateVector x = t.stateAt(Eigen::Vector3d(1, 2, 3), 2.0);
  const core::StateVector xd = dyn.derivative<double>(x, t.u);
  EXPECT_LT(xd.tail<13>().norm(), 1e-8);
  EXPECT_NEAR(xd[sx::kPos + 0], 6.0 * std::cos(2.0), 1e-12);
  EXPECT_NEAR(xd[sx::kPos + 1], 6.0 * std::sin(2.0), 1e-12);
}

TEST(Trim, ReportsFailureWhenThrustCannotHoldTheSpeed) {
  AirframeParams a = airframe("edge540");
  a.propeller.b_t_N_per_s = 0.05;  // max thrust 0.01 N: no level flight
  const TrimResult t = trimLevelFlight(a, 5.0);
  EXPECT_FALSE(t.success);
  EXPECT_NE(t.message.find("no level-flight trim"), std::string::npos) << t.message;
  EXPECT_NE(formatTrim(t).find("FAILED"), std::string::npos);
  EXPECT_FALSE(trimLevelFlight(a, -1.0).success);
  EXPECT_FALSE(trimLevelFlight(a, std::nan("")).success);
}

TEST(Trim, FormatNamesTheTrimValues) {
  const TrimResult t = trimLevelFlight(airframe("edge540"), 5.0);
  const std::string s = formatTrim(t);
  for (const char* word : {"edge540", "ok", "pitch", "elevator", "throttle", "thrust", "residual"}) {
    EXPECT_NE(s.find(word), std::string::npos) << word << " missing in\n" << s;
  }
}

}  // namespace
}  // namespace aerobat::model
