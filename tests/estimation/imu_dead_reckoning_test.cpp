#include "aerobat/estimation/imu_dead_reckoning.hpp"

#include <gtest/gtest.h>

#include "aerobat/core/rotation.hpp"

namespace aerobat::estimation {
namespace {

TEST(ImuDeadReckoning, HoverWithPerfectImuStaysPut) {
  ImuDeadReckoning dr;
  NavState s0;
  s0.p_W = {1, 2, 3};
  dr.reset(s0);
  for (int i = 1; i <= 1000; ++i) {
    core::ImuSample imu;
    imu.header.t_sample_ns = i * 10 * core::kNsPerMs;
    imu.accel_B = {0, 0, 9.81};  // specific force at rest, z up
    dr.addImu(imu);
  }
  EXPECT_NEAR((dr.current().p_W - s0.p_W).norm(), 0.0, 1e-9);
}

TEST(ImuDeadReckoning, ConstantYawRateAndForwardAccelerationMatchAnalytic) {
  // Level flight: constant yaw rate w and zero body acceleration except centripetal.
  ImuDeadReckoning dr;
  NavState s0;
  const double v = 5.0, w = 0.5;
  s0.v_W = {v, 0, 0};
  dr.reset(s0);
  const double dt = 0.001;
  for (int i = 1; i <= 2000; ++i) {
    core::ImuSample imu;
    imu.header.t_sample_ns = core::secondsToNs(i * dt);
    imu.gyro_B = {0, 0, w};
    imu.accel_B = {0, v * w, 9.81};  // centripetal toward body +y (left turn)
    dr.addImu(imu);
  }
  const double t = 2.0, r = v / w;
  const Eigen::Vector3d expected(r * std::sin(w * t), r * (1 - std::cos(w * t)), 0);
  EXPECT_NEAR((dr.current().p_W - expected).norm(), 0.0, 0.02);
  EXPECT_NEAR(core::rotationToEuler<double>(dr.current().R_BtoW).z(), w * t, 1e-6);
}

TEST(ImuDeadReckoning, BiasMakesItDrift) {
  ImuDeadReckoning dr;
  dr.reset(NavState{});
  for (int i = 1; i <= 1000; ++i) {
    core::ImuSample imu;
    imu.header.t_sample_ns = i * 10 * core::kNsPerMs;
    imu.accel_B = {0.1, 0, 9.81};
    dr.addImu(imu);
  }
  EXPECT_NEAR(dr.current().p_W.x(), 0.5 * 0.1 * 100.0, 0.1);  // ½ b t²
}

TEST(NavState, RoundTripsThroughTheStateVector) {
  core::StateVector x = core::StateVector::Random();
  x[core::sx::kEuler + 1] = 0.3;  // keep pitch inside (-pi/2, pi/2)
  for (int i = 0; i < 3; ++i) x[core::sx::kEuler + i] = core::wrapAngle(x[core::sx::kEuler + i]);
  core::StateVector y = x;
  y.segment<3>(core::sx::kPos).setZero();
  writeNavState(navStateFrom(x, 0), y);
  EXPECT_NEAR((x - y).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace aerobat::estimation
