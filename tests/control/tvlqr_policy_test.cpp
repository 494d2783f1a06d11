#include "aerobat/control/tvlqr_policy.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace aerobat::control {
namespace {

TvlqrPolicy makePolicy() {
  TvlqrPolicy p;
  p.nominal.t_start_ns = core::kNsPerSec;
  p.nominal.h_s = 0.1;
  for (int k = 0; k <= 4; ++k) {
    core::StateVector x = core::StateVector::Zero();
    x[core::sx::kPos] = 0.5 * k;  // 5 m/s along x
    core::StateVector xd = core::StateVector::Zero();
    xd[core::sx::kPos] = 5.0;
    core::InputVector u;
    u << 0.0, 0.0, 0.0, 0.4;
    p.nominal.x.push_back(x);
    p.nominal.xdot.push_back(xd);
    p.nominal.u.push_back(u);
  }
  p.t_gain_start_ns = core::kNsPerSec;
  p.gain_dt_s = 0.2;
  GainMatrix k0 = GainMatrix::Zero(), k1 = GainMatrix::Zero();
  k0(3, core::sx::kPos + 2) = -1.0;  // throttle from altitude error
  k1(3, core::sx::kPos + 2) = -3.0;
  p.gains = {k0, k1, k1};
  return p;
}

TEST(TvlqrPolicy, OnTheNominalReturnsTheNominalInput) {
  const TvlqrPolicy p = makePolicy();
  const core::TimeNs t = core::kNsPerSec + 150 * core::kNsPerMs;
  const core::InputVector u = p.evaluate(t, p.nominal.stateAt(t), InputLimits{});
  EXPECT_NEAR((u - p.nominal.inputAt(t)).norm(), 0.0, 1e-12);
}

TEST(TvlqrPolicy, FeedbackUsesInterpolatedGains) {
  const TvlqrPolicy p = makePolicy();
  const core::TimeNs t = core::kNsPerSec + 100 * core::kNsPerMs;  // halfway between k0 and k1
  core::StateVector x = p.nominal.stateAt(t);
  x[core::sx::kPos + 2] -= 0.1;  // 10 cm low
  const core::InputVector u = p.evaluate(t, x, InputLimits{});
  EXPECT_NEAR(u[3], 0.4 + 2.0 * 0.1, 1e-12);
}

TEST(TvlqrPolicy, ClampsToInputLimits) {
  const TvlqrPolicy p = makePolicy();
  const core::TimeNs t = core::kNsPerSec + 300 * core::kNsPerMs;
  core::StateVector x = p.nominal.stateAt(t);
  x[core::sx::kPos + 2] -= 10.0;
  EXPECT_DOUBLE_EQ(p.evaluate(t, x, InputLimits{})[3], 1.0);
}

TEST(TvlqrPolicy, YawErrorIsWrapped) {
  core::StateVector x = core::StateVector::Zero(), x0 = core::StateVector::Zero();
  x[core::sx::kEuler + 2] = 3.1;
  x0[core::sx::kEuler + 2] = -3.1;
  EXPECT_NEAR(stateError(x, x0)[core::sx::kEuler + 2], 6.2 - 2 * M_PI, 1e-12);
}

}  // namespace
}  // namespace aerobat::control
