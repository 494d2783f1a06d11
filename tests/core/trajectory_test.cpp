#include "aerobat/core/trajectory.hpp"

#include <gtest/gtest.h>

#include "aerobat/core/random.hpp"

namespace aerobat::core {
namespace {

// A trajectory whose knots sample a cubic polynomial exactly: the Hermite spline reproduces it.
Trajectory cubicTrajectory(double h, int n, StateVector& a, StateVector& b, StateVector& c, StateVector& d) {
  Rng rng(7);
  for (int i = 0; i < kStateDim; ++i) {
    a[i] = rng.normal();
    b[i] = rng.normal();
    c[i] = rng.normal();
    d[i] = rng.normal();
  }
  Trajectory traj;
  traj.t_start_ns = 2 * kNsPerSec;
  traj.h_s = h;
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    traj.x.push_back(a + b * t + c * t * t + d * t * t * t);
    traj.xdot.push_back(b + 2 * c * t + 3 * d * t * t);
    InputVector u;
    u << k, 2 * k, -k, 0.5;
    traj.u.push_back(u);
  }
  return traj;
}

TEST(Trajectory, HermiteReproducesKnotsAndDerivatives) {
  StateVector a, b, c, d;
  const Trajectory traj = cubicTrajectory(0.1, 10, a, b, c, d);
  EXPECT_EQ(traj.intervals(), 10);
  EXPECT_NEAR(traj.durationS(), 1.0, 1e-12);
  for (int k = 0; k <= 10; ++k) {
    const TimeNs t = traj.t_start_ns + secondsToNs(k * 0.1);
    EXPECT_NEAR((traj.stateAt(t) - traj.x[k]).norm(), 0.0, 1e-9) << k;
    EXPECT_NEAR((traj.stateRateAt(t) - traj.xdot[k]).norm(), 0.0, 1e-6) << k;
    EXPECT_NEAR((traj.inputAt(t) - traj.u[k]).norm(), 0.0, 1e-9) << k;
  }
}

TEST(Trajectory, HermiteIsExactForCubicsBetweenKnots) {
  StateVector a, b, c, d;
  const Trajectory traj = cubicTrajectory(0.1, 10, a, b, c, d);
  for (double t = 0.0; t <= 1.0; t += 0.0137) {
    const StateVector expected = a + b * t + c * t * t + d * t * t * t;
    EXPECT_NEAR((traj.stateAt(traj.t_start_ns + secondsToNs(t)) - expected).norm(), 0.0, 1e-6) << t;
  }
}

TEST(Trajectory, MidpointMatchesHermiteSimpsonCollocationPoint) {
  // thesis eq. 4.2: x_c = (x_k + x_k+1)/2 + h (f_k - f_k+1)/8, u_c = (u_k + u_k+1)/2
  StateVector a, b, c, d;
  const Trajectory traj = cubicTrajectory(0.2, 5, a, b, c, d);
  for (int k = 0; k < 5; ++k) {
    const TimeNs t = traj.t_start_ns + secondsToNs((k + 0.5) * traj.h_s);
    const StateVector xc = 0.5 * (traj.x[k] + traj.x[k + 1]) + traj.h_s * (traj.xdot[k] - traj.xdot[k + 1]) / 8.0;
    EXPECT_NEAR((traj.stateAt(t) - xc).norm(), 0.0, 1e-9);
    EXPECT_NEAR((traj.inputAt(t) - 0.5 * (traj.u[k] + traj.u[k + 1])).norm(), 0.0, 1e-9);
  }
}

TEST(Trajectory, ClampsOutsideItsSpan) {
  StateVector a, b, c, d;
  const Trajectory traj = cubicTrajectory(0.1, 10, a, b, c, d);
  EXPECT_EQ(traj.stateAt(0), traj.x.front());
  EXPECT_NEAR((traj.stateAt(traj.tEndNs() + kNsPerSec) - traj.x.back()).norm(), 0.0, 1e-12);
  EXPECT_EQ(traj.inputAt(traj.tEndNs() + kNsPerSec), traj.u.back());
}

}  // namespace
}  // namespace aerobat::core
