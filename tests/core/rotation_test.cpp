#include "aerobat/core/rotation.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "aerobat/core/random.hpp"

namespace aerobat::core {
namespace {

Eigen::Vector3d randomEuler(Rng& rng) {
  return {rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5), rng.uniform(-3.1, 3.1)};
}

TEST(Rotation, EulerRoundTrip) {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d e = randomEuler(rng);
    const Eigen::Matrix3d r = eulerToRotation<double>(e);
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d back = rotationToEuler<double>(r);
    EXPECT_NEAR((eulerToRotation<double>(back) - r).norm(), 0.0, 1e-9);
    EXPECT_NEAR((back - e).norm(), 0.0, 1e-9);
  }
}

TEST(Rotation, EulerZyxOrder) {
  // Pure yaw of +90 deg maps body x to world y.
  const Eigen::Matrix3d r = eulerToRotation<double>(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_NEAR((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  // Positive pitch (z-y-x, REP-103 with z up) points the nose down: body x gets -z.
  const Eigen::Matrix3d p = eulerToRotation<double>(Eigen::Vector3d(0, 0.3, 0));
  EXPECT_LT((p * Eigen::Vector3d::UnitX()).z(), 0.0);
}

TEST(Rotation, EulerRateMapsAreInverses) {
  Rng rng(2);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d e = randomEuler(rng);
    const Eigen::Matrix3d m = eulerRateToBodyRate<double>(e) * bodyRateToEulerRate<double>(e);
    EXPECT_NEAR((m - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  }
}

TEST(Rotation, EulerRateMatchesFiniteDifferenceOfRotation) {
  // omega_B^ = R^T dR/dt: check R_omega against a numerical derivative.
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d e = randomEuler(rng);
    const Eigen::Vector3d e_dot(rng.normal(), rng.normal(), rng.normal());
    const double dt = 1e-6;
    const Eigen::Matrix3d r0 = eulerToRotation<double>(e - 0.5 * dt * e_dot);
    const Eigen::Matrix3d r1 = eulerToRotation<double>(e + 0.5 * dt * e_dot);
    const Eigen::Matrix3d r = eulerToRotation<double>(e);
    const Eigen::Matrix3d omega_hat = r.transpose() * (r1 - r0) / dt;
    const Eigen::Vector3d omega = vee<double>(omega_hat);
    EXPECT_NEAR((omega - eulerRateToBodyRate<double>(e) * e_dot).norm(), 0.0, 1e-6);
  }
}

TEST(So3, ExpLogRoundTrip) {
  Rng rng(4);
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d phi(rng.normal(), rng.normal(), rng.normal());
    phi *= rng.uniform(0.0, 3.1) / phi.norm();
    if (i % 10 == 0) phi *= 1e-7;  // small-angle branch
    const Eigen::Matrix3d r = so3::exp<double>(phi);
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((so3::log<double>(r) - phi).norm(), 0.0, 1e-8);
  }
}

TEST(So3, LogNearPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  for (const double angle : {M_PI - 1e-3, M_PI - 1e-6}) {
    const Eigen::Vector3d phi = axis * angle;
    EXPECT_NEAR((so3::log<double>(so3::exp<double>(phi)) - phi).norm(), 0.0, 1e-6);
  }
}

TEST(So3, RightJacobianFirstOrder) {
  // exp(phi + d) ~ exp(phi) exp(J_r(phi) d)
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d phi(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d d = 1e-6 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Matrix3d lhs = so3::exp<double>(phi + d);
    const Eigen::Matrix3d rhs = so3::exp<double>(phi) * so3::exp<double>(so3::rightJacobian<double>(phi) * d);
    EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-11);
    EXPECT_NEAR((so3::rightJacobian<double>(phi) * so3::rightJacobianInverse<double>(phi) -
                 Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  }
}

TEST(Se23, ExpLogRoundTripAndGroupLaws) {
  Rng rng(6);
  for (int i = 0; i < 500; ++i) {
    Eigen::Matrix<double, 9, 1> xi;
    for (int j = 0; j < 9; ++j) xi[j] = rng.normal();
    xi.head<3>() *= rng.uniform(0.0, 3.0) / xi.head<3>().norm();
    const ExtendedPose<double> x = se23::exp<double>(xi);
    EXPECT_NEAR((se23::log<double>(x) - xi).norm(), 0.0, 1e-7);
    const ExtendedPose<double> e = x * x.inverse();
    EXPECT_NEAR((e.R_BtoW - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(e.v_W.norm() + e.p_W.norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace aerobat::core
