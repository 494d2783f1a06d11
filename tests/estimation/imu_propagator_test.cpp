#include "aerobat/estimation/imu_propagator.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <Eigen/Cholesky>

#include "aerobat/core/rotation.hpp"
#include "aerobat/estimation/s_ukf_lg.hpp"
#include "aerobat/estimation/state_helper.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/integrator.hpp"
#include "aerobat/model/trim.hpp"
#include "aerobat/sim/imu_model.hpp"
#include "flight_fixture.hpp"

namespace aerobat::estimation {
namespace {

/// Invariant error e with `a` = exp(e) * `b` (file comment of filter_state.hpp).
Eigen::Matrix<double, err::kImuDim, 1> invariantError(const ImuState& a, const ImuState& b) {
  Eigen::Matrix<double, err::kImuDim, 1> e;
  const Eigen::Vector3d phi = core::so3::log<double>(Eigen::Matrix3d(a.R_BtoW * b.R_BtoW.transpose()));
  const Eigen::Matrix3d dR = core::so3::exp<double>(phi);
  const Eigen::Matrix3d J_inv = core::so3::leftJacobianInverse<double>(phi);
  e << phi, J_inv * (a.v_W - dR * b.v_W), J_inv * (a.p_W - dR * b.p_W), a.bg_B - b.bg_B, a.ba_B - b.ba_B;
  return e;
}

TEST(ImuPropagator, MatchesFixedWingDynamicsWithPerfectImu) {
  // Fly the flat-plate model (RK4, as the sim task does) from a trim with smooth control
  // inputs, and feed its exact specific force and body rate to the filter at 100 Hz.
  const model::AirframeParams params = model::loadAirframe(testing::sourcePath("config/airframes/edge540.yaml"));
  const model::FixedWingDynamics dynamics(params);
  const model::TrimResult trim = model::trimLevelFlight(params, 8.0);
  ASSERT_TRUE(trim.success) << trim.message;
  core::StateVector x = trim.stateAt(Eigen::Vector3d(0.0, 0.0, 2.0), 0.3);
  core::InputVector u = trim.u;

  SUkfLg filter;
  NavState start = navStateFrom(x, 0);
  filter.reset(start);
  const double dt = 0.01;
  double max_rate = 0.0;
  for (int k = 1; k <= 400; ++k) {  // 4 s
    const double t = k * dt;
    x = model::rk4Step(dynamics, x, u, dt, 4);
    core::ImuSample imu;
    imu.header.t_sample_ns = core::secondsToNs(t);
    imu.accel_B = dynamics.specificForce_B(x, u);  // the input held over the last interval
    imu.gyro_B = x.segment<3>(core::sx::kOmega);
    filter.addImu(imu);
    max_rate = std::max(max_rate, imu.gyro_B.norm());
    // Next interval: smooth aileron / elevator / rudder rate commands.
    core::InputVector next = trim.u;
    next[0] = 0.6 * std::sin(2.0 * testing::kTwoPi * 0.4 * t);
    next[1] = 0.3 * std::sin(testing::kTwoPi * 0.7 * t);
    next[2] = 0.2 * std::sin(testing::kTwoPi * 0.5 * t);
    u = model::clampInput(params, next);
  }
  ASSERT_GT(max_rate, 0.5) << "the manoeuvre should rotate the aircraft noticeably";
  const NavState truth = navStateFrom(x, core::secondsToNs(4.0));
  const NavState est = filter.current();
  std::cout << "after 4 s from trim with manoeuvres: position error " << (est.p_W - truth.p_W).norm()
            << " m, velocity error " << (est.v_W - truth.v_W).norm() << " m/s, attitude error "
            << testing::attitudeError(truth.R_BtoW, est.R_BtoW).norm() << " rad\n";
  EXPECT_EQ(est.t_ns, truth.t_ns);
  EXPECT_LT((est.p_W - truth.p_W).norm(), 0.02);  // m, after ~32 m of flight
  EXPECT_LT((est.v_W - truth.v_W).norm(), 0.01);  // m/s
  EXPECT_LT(testing::attitudeError(truth.R_BtoW, est.R_BtoW).norm(), 1e-3);  // rad
  EXPECT_LT((est.omega_B - truth.omega_B).norm(), 1e-9);

  // The covariance stays symmetric positive definite.
  const Matrix15d P = filter.filterState().P.topLeftCorner<15, 15>();
  EXPECT_LT((P - P.transpose()).norm(), 1e-12 * P.norm());
  EXPECT_EQ(Eigen::LLT<Matrix15d>(P).info(), Eigen::Success);
  EXPECT_EQ(Eigen::LLT<Matrix9d>(filter.currentNavCovariance()).info(), Eigen::Success);
  EXPECT_GT(est.cov_diag.minCoeff(), 0.0);
}

TEST(ImuPropagator, TransitionMatchesNumericalErrorPropagation) {
  ImuNoiseOptions noise;
  const ImuPropagator prop(noise);
  ImuState s0;
  s0.t_ns = 0;
  s0.R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(0.3, -0.2, 1.0));
  s0.v_W = Eigen::Vector3d(5.0, -1.0, 0.5);
  s0.p_W = Eigen::Vector3d(10.0, 4.0, 1.5);
  s0.bg_B = Eigen::Vector3d(0.01, -0.02, 0.005);
  s0.ba_B = Eigen::Vector3d(0.1, 0.05, -0.1);
  const ImuMeasurement m0{0, Eigen::Vector3d(0.5, -1.0, 2.0), Eigen::Vector3d(1.0, 2.0, 9.0)};
  const ImuMeasurement m1{core::secondsToNs(0.01), Eigen::Vector3d(0.6, -0.8, 2.2), Eigen::Vector3d(1.2, 1.5, 9.5)};
  ImuState s1 = s0;
  ImuPropagator::integrate(s1, m0, m1);
  Matrix15d Phi, Q;
  prop.transition(s0, s1, 0.01, Phi, Q);

  const double eps = 1e-6;
  for (int j = 0; j < err::kImuDim; ++j) {
    Eigen::Matrix<double, err::kImuDim, 1> e0 = Eigen::Matrix<double, err::kImuDim, 1>::Zero();
    e0[j] = eps;
    ImuState sp = s0, sm = s0;
    StateHelper::retractImu(sp, e0);
    StateHelper::retractImu(sm, -e0);
    ImuPropagator::integrate(sp, m0, m1);
    ImuPropagator::integrate(sm, m0, m1);
    const Eigen::Matrix<double, err::kImuDim, 1> col = (invariantError(sp, s1) - invariantError(sm, s1)) / (2 * eps);
    // Phi is the exponential of the averaged F (eq. 5.8); the bias columns vary along the step,
    // which costs O(dt^2 |F| |dF/dt|) ~ 1e-5 against the exact product integral.
    EXPECT_LT((col - Phi.col(j)).norm(), 1e-4) << "column " << j << "\nnumerical " << col.transpose()
                                                << "\nPhi       " << Phi.col(j).transpose();
  }
  // Noise enters velocity with variance ~ sigma_a^2 dt^2 per sample, attitude ~ sigma_g^2 dt^2.
  const double q_vel = Q.block<3, 3>(err::kVel, err::kVel).trace() / 3.0;
  EXPECT_NEAR(q_vel, 1e-4, 0.3e-4);
  EXPECT_LT((Q - Q.transpose()).norm(), 1e-15);
}

TEST(ImuPropagator, CovarianceMatchesMonteCarloSpread) {
  // IMU only: the average NEES of the propagated state over seeds is about 3 per 3-dof block.
  testing::FlightProfile profile = testing::hallwayCornerProfile();
  profile.duration = 6.0;
  const testing::KinematicFlight flight(profile);
  const int runs = 40;
  double nees_att = 0.0, nees_vel = 0.0, nees_pos = 0.0;
  for (int seed = 1; seed <= runs; ++seed) {
    sim::ImuOptions io;
    io.random_bias_sign = true;  // the filter's prior: zero-mean bias with sigma = magnitude
    sim::ImuModel imu(io, static_cast<std::uint64_t>(seed));
    EstimatorOptions eo;
    eo.initial_attitude_sigma = 1e-6;  // start at the truth: only the IMU noise and bias matter
    eo.initial_velocity_sigma = 1e-6;
    eo.initial_position_sigma = 1e-6;
    SUkfLg filter(eo);
    filter.reset(testing::truthNav(flight.at(0.0), 0));
    for (int k = 0; k <= 600; ++k) {
      const core::TimeNs t = k * 10 * core::kNsPerMs;
      const testing::FlightSample s = flight.at(core::nsToSeconds(t));
      filter.addImu(imu.measure(t, s.specific_force_B, s.omega_B));
    }
    const testing::FlightSample s = flight.at(6.0);
    const NavState e = filter.current();
    const Matrix9d P = filter.currentNavCovariance();
    const Eigen::Vector3d da = testing::attitudeError(s.R_BtoW, e.R_BtoW), dv = s.v_W - e.v_W, dp = s.p_W - e.p_W;
    nees_att += da.dot(P.block<3, 3>(0, 0).ldlt().solve(da)) / runs;
    nees_vel += dv.dot(P.block<3, 3>(3, 3).ldlt().solve(dv)) / runs;
    nees_pos += dp.dot(P.block<3, 3>(6, 6).ldlt().solve(dp)) / runs;
  }
  std::cout << "IMU-only NEES after 6 s over " << runs << " runs: attitude " << nees_att << ", velocity "
            << nees_vel << ", position " << nees_pos << "\n";
  // 40 runs: the mean of chi^2(3) has a standard deviation of ~0.4.
  EXPECT_GT(nees_att, 2.0);
  EXPECT_LT(nees_att, 4.5);
  EXPECT_GT(nees_vel, 2.0);
  EXPECT_LT(nees_vel, 4.5);
  EXPECT_GT(nees_pos, 2.0);
  EXPECT_LT(nees_pos, 4.5);
}

TEST(ImuInterpolation, IsLinearAndClamped) {
  const ImuMeasurement a{0, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};
  const ImuMeasurement b{100, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(3, 3, 3)};
  EXPECT_TRUE(interpolate(a, b, 25).gyro_B.isApprox(Eigen::Vector3d(0.25, 0.5, 0.75)));
  EXPECT_TRUE(interpolate(a, b, 50).accel_B.isApprox(Eigen::Vector3d(2, 2, 2)));
  EXPECT_TRUE(interpolate(a, b, -5).accel_B.isApprox(a.accel_B));
  EXPECT_TRUE(interpolate(a, b, 500).gyro_B.isApprox(b.gyro_B));
  EXPECT_EQ(interpolate(a, b, 25).t_ns, 25);
}

}  // namespace
}  // namespace aerobat::estimation
