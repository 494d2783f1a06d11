#include "aerobat/control/tvlqr.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "aerobat/control/lqr.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/integrator.hpp"
#include "aerobat/model/trim.hpp"

namespace aerobat::control {
namespace {

namespace sx = core::sx;

model::AirframeParams edge540() {
  const char* env = std::getenv("AEROBAT_SOURCE_DIR");
  const std::filesystem::path root =
      env ? std::filesystem::path(env) : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
  return model::loadAirframe(root / "config/airframes/edge540.yaml");
}

/// A, B by autodiff (control stays free of planning; this is what model::linearize does).
Linearization jetLinearization(const model::FixedWingDynamics& dyn) {
  return [&dyn](const core::StateVector& x, const core::InputVector& u, StateMatrix& A, InputMatrix& B) {
    using Jet = ceres::Jet<double, 20>;
    core::StateVec<Jet> xj;
    core::InputVec<Jet> uj;
    for (int i = 0; i < 16; ++i) xj[i] = Jet(x[i], i);
    for (int i = 0; i < 4; ++i) uj[i] = Jet(u[i], 16 + i);
    const core::StateVec<Jet> f = dyn.derivative<Jet>(xj, uj);
    for (int r = 0; r < 16; ++r) {
      A.row(r) = f[r].v.head<16>().transpose();
      B.row(r) = f[r].v.tail<4>().transpose();
    }
  };
}

/// Level trim flight along +x for `duration_s`, knots every 0.1 s.
core::Trajectory trimTrajectory(const model::FixedWingDynamics& dyn, const model::TrimResult& trim, double duration_s) {
  core::Trajectory t;
  t.t_start_ns = 5 * core::kNsPerSec;
  t.h_s = 0.1;
  const int n = static_cast<int>(std::lround(duration_s / t.h_s));
  const Eigen::Vector3d v_W = core::eulerToRotation<double>(trim.x.segment<3>(sx::kEuler)) * trim.x.segment<3>(sx::kVel);
  for (int k = 0; k <= n; ++k) {
    t.x.push_back(trim.stateAt(Eigen::Vector3d(0, 0, 1.5) + v_W * (k * t.h_s), 0.0));
    t.u.push_back(trim.u);
    t.xdot.push_back(dyn.derivative<double>(t.x.back(), t.u.back()));
  }
  t.feasible = true;
  return t;
}

class TvlqrTest : public ::testing::Test {
 protected:
  model::AirframeParams airframe_ = edge540();
  model::FixedWingDynamics dyn_{airframe_};
  model::TrimResult trim_ = model::trimLevelFlight(airframe_, 6.0);
  TvlqrOptions options_;  // thesis weights
};

TEST_F(TvlqrTest, GainsConvergeBackwardsToTheLqrGain) {
  ASSERT_TRUE(trim_.success);
  const core::Trajectory nominal = trimTrajectory(dyn_, trim_, 6.0);
  const TvlqrSolver solver(options_);
  const TvlqrResult res = solver.solve(nominal, jetLinearization(dyn_), 7);
  ASSERT_TRUE(res.ok);
  ASSERT_TRUE(res.policy.valid());
  EXPECT_EQ(res.policy.seq, 7U);
  EXPECT_EQ(res.policy.t_gain_start_ns, nominal.t_start_ns);
  EXPECT_NEAR(res.policy.gain_dt_s * (res.policy.gains.size() - 1), nominal.durationS(), 1e-12);

  StateMatrix A;
  InputMatrix B;
  jetLinearization(dyn_)(trim_.x, trim_.u, A, B);
  const StateMatrix Q = options_.Q_diag.asDiagonal();
  const Eigen::Matrix4d R = options_.R_diag.asDiagonal();
  const LqrSolution<16, 4> lqr = lqrGain(A, B, Q, R);
  ASSERT_TRUE(lqr.success) << "CARE residual " << lqr.care_residual;

  // Far from T the time-varying gain is the infinite-horizon one; at T it is −R⁻¹BᵀQ_f.
  const double rel0 = (res.policy.gains.front() - lqr.K).norm() / lqr.K.norm();
  const auto rel = [&](const GainMatrix& K) { return (K - lqr.K).norm() / lqr.K.norm(); };
  std::printf("relative gain error to LQR: K(0) %.2e, K(T/2) %.2e, K(T) %.2e\n", rel(res.policy.gains.front()),
              rel(res.policy.gains[res.policy.gains.size() / 2]), rel(res.policy.gains.back()));
  EXPECT_LT(rel0, 1e-3) << "K(0):\n" << res.policy.gains.front() << "\nLQR:\n" << lqr.K;
  const GainMatrix K_T = -R.inverse() * B.transpose() * StateMatrix(options_.Qf_diag.asDiagonal());
  EXPECT_LT((res.policy.gains.back() - K_T).norm(), 1e-9 * K_T.norm());
  // The relative error decreases going back from T.
  const std::size_t mid = res.policy.gains.size() / 2;
  const double rel_mid = (res.policy.gains[mid] - lqr.K).norm() / lqr.K.norm();
  const double rel_end = (res.policy.gains.back() - lqr.K).norm() / lqr.K.norm();
  EXPECT_LT(rel0, rel_mid + 1e-12);
  EXPECT_LT(rel_mid, rel_end);
}

TEST_F(TvlqrTest, EvaluatesToTheNominalInputOnTheNominal) {
  const core::Trajectory nominal = trimTrajectory(dyn_, trim_, 1.0);
  const TvlqrResult res = TvlqrSolver(options_).solve(nominal, jetLinearization(dyn_));
  ASSERT_TRUE(res.ok);
  const core::TimeNs t = nominal.t_start_ns + core::secondsToNs(0.37);
  const core::InputVector u = res.policy.evaluate(t, nominal.stateAt(t), InputLimits{});
  EXPECT_LT((u - trim_.u).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(TvlqrTest, ClosedLoopTrackingOfAPerturbedTrimFlightConverges) {
  const core::Trajectory nominal = trimTrajectory(dyn_, trim_, 4.0);
  const TvlqrResult res = TvlqrSolver(options_).solve(nominal, jetLinearization(dyn_));
  ASSERT_TRUE(res.ok);
  InputLimits limits;
  limits.u_min << -airframe_.limits.surface_rate_max_rad_s, airframe_.limits.throttle_min;
  limits.u_max << airframe_.limits.surface_rate_max_rad_s, airframe_.limits.throttle_max;

  core::StateVector x = nominal.x.front();
  x[sx::kPos + 1] += 0.2;    // 0.2 m to the left
  x[sx::kPos + 2] -= 0.2;    // 0.2 m low
  x[sx::kEuler + 0] += 0.05;  // 0.05 rad roll, pitch and yaw
  x[sx::kEuler + 1] += 0.05;
  x[sx::kEuler + 2] -= 0.05;
  const auto error = [&](core::TimeNs t) {
    const core::StateVector dx = stateError(x, nominal.stateAt(t));
    return Eigen::Vector2d(dx.head<3>().norm(), dx.segment<3>(sx::kEuler).norm());
  };
  const Eigen::Vector2d e0 = error(nominal.t_start_ns);
  const double dt = 0.01;  // 100 Hz control, as the control task
  core::TimeNs t = nominal.t_start_ns;
  double worst_position = 0.0;
  for (int k = 0; k < 300; ++k) {
    const core::InputVector u = res.policy.evaluate(t, x, limits);
    x = model::rk4Step(dyn_, x, u, dt, 4);
    t += core::secondsToNs(dt);
    worst_position = std::max(worst_position, error(t)[0]);
  }
  const Eigen::Vector2d e3 = error(t);
  std::printf("tracking error: position %.4f -> %.4f m (worst %.3f), attitude %.4f -> %.4f rad after 3 s\n", e0[0],
              e3[0], worst_position, e0[1], e3[1]);
  EXPECT_LT(e3[0], e0[0] / 10.0);
  EXPECT_LT(e3[1], e0[1] / 5.0);
  EXPECT_LT(worst_position, 1.0);  // no excursion on the way
}

TEST_F(TvlqrTest, RejectsADegenerateNominal) {
  core::Trajectory one;
  one.x.push_back(trim_.x);
  one.u.push_back(trim_.u);
  one.xdot.push_back(dyn_.derivative<double>(trim_.x, trim_.u));
  one.h_s = 0.1;
  EXPECT_FALSE(TvlqrSolver(options_).solve(one, jetLinearization(dyn_)).ok);
  EXPECT_FALSE(TvlqrSolver(options_).solve(core::Trajectory{}, jetLinearization(dyn_)).ok);
}

TEST(TvlqrOptions, ReadsWeightsAndRejectsBadOnes) {
  const core::ConfigNode ok = core::ConfigNode::parse(
      "control: {R: [2, 2, 2, 3], riccati_step_s: 0.005, gain_dt_s: 0.02}", "test.yaml");
  const TvlqrOptions o = TvlqrOptions::fromConfig(ok.child("control"));
  EXPECT_EQ(o.R_diag[3], 3.0);
  EXPECT_EQ(o.Q_diag[0], 10.0);  // thesis default
  EXPECT_EQ(o.step_s, 0.005);
  const core::ConfigNode bad = core::ConfigNode::parse("control: {R: [1, 0, 1, 1]}", "test.yaml");
  EXPECT_THROW((void)TvlqrOptions::fromConfig(bad.child("control")), core::ConfigError);
  const core::ConfigNode short_q = core::ConfigNode::parse("control: {Q: [1, 2]}", "test.yaml");
  EXPECT_THROW((void)TvlqrOptions::fromConfig(short_q.child("control")), core::ConfigError);
}

}  // namespace
}  // namespace aerobat::control
