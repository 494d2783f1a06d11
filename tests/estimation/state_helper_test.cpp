#include "aerobat/estimation/state_helper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "aerobat/core/random.hpp"
#include "aerobat/core/rotation.hpp"

namespace aerobat::estimation {
namespace {

Eigen::MatrixXd randomSpd(int n, std::uint64_t seed) {
  core::Rng rng(seed);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = rng.normal();
  }
  return A * A.transpose() * 1e-3 + Eigen::MatrixXd::Identity(n, n) * 1e-4;
}

FilterState sampleState() {
  NavState nav;
  nav.R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(0.2, -0.1, 2.0));
  nav.v_W = {4.0, -2.0, 0.3};
  nav.p_W = {12.0, 7.0, 1.5};
  FilterState s = StateHelper::initialState(nav, Eigen::Vector3d(0.01, 0.1, 0.05), 0.01, 0.1);
  s.P = randomSpd(err::kImuDim, 3);
  return s;
}

TEST(StateHelper, RetractIsLeftMultiplicationOnTheGroups) {
  FilterState s = sampleState();
  StateHelper::augmentClone(s, 1);
  const FilterState before = s;
  Eigen::VectorXd dx(s.dim());
  for (int i = 0; i < s.dim(); ++i) dx[i] = 0.01 * std::sin(1.0 + i);
  StateHelper::retract(s, dx);
  const Eigen::Vector3d phi = dx.head<3>();
  const Eigen::Matrix3d dR = core::so3::exp<double>(phi), J = core::so3::leftJacobian<double>(phi);
  EXPECT_TRUE(s.imu.R_BtoW.isApprox(dR * before.imu.R_BtoW, 1e-12));
  EXPECT_TRUE(s.imu.v_W.isApprox(dR * before.imu.v_W + J * dx.segment<3>(3), 1e-12));
  EXPECT_TRUE(s.imu.p_W.isApprox(dR * before.imu.p_W + J * dx.segment<3>(6), 1e-12));
  EXPECT_TRUE(s.imu.bg_B.isApprox(before.imu.bg_B + dx.segment<3>(9)));
  EXPECT_TRUE(s.imu.ba_B.isApprox(before.imu.ba_B + dx.segment<3>(12)));
  const Eigen::Vector3d phi_c = dx.segment<3>(15);
  EXPECT_TRUE(s.clones[0].R_BtoW.isApprox(core::so3::exp<double>(phi_c) * before.clones[0].R_BtoW, 1e-12));
  EXPECT_TRUE(s.clones[0].p_W.isApprox(core::so3::exp<double>(phi_c) * before.clones[0].p_W +
                                           core::so3::leftJacobian<double>(phi_c) * dx.segment<3>(18),
                                       1e-12));
}

TEST(StateHelper, AugmentCopiesThePoseBlocksAndRemoveUndoesIt) {
  FilterState s = sampleState();
  StateHelper::augmentClone(s, 7);
  const Eigen::MatrixXd P1 = s.P;
  StateHelper::augmentClone(s, 8);
  ASSERT_EQ(s.dim(), 15 + 12);
  ASSERT_EQ(s.clones.size(), 2U);
  EXPECT_EQ(s.clones[1].id, 8U);
  EXPECT_TRUE(s.clones[1].R_BtoW.isApprox(s.imu.R_BtoW));
  EXPECT_TRUE(s.clones[1].p_W.isApprox(s.imu.p_W));
  const int c = FilterState::cloneOffset(1);
  // eq. 5.11 with J = selection of [phi, rho]: the clone rows are the attitude and position rows.
  EXPECT_TRUE(s.P.block(c, 0, 3, s.dim() - 6).isApprox(s.P.block(err::kAtt, 0, 3, s.dim() - 6)));
  EXPECT_TRUE(s.P.block(c + 3, 0, 3, s.dim() - 6).isApprox(s.P.block(err::kPos, 0, 3, s.dim() - 6)));
  const Eigen::Matrix3d P_cc_att = s.P.block<3, 3>(c, c), P_att = s.P.block<3, 3>(err::kAtt, err::kAtt);
  const Eigen::Matrix3d P_cc_pos = s.P.block<3, 3>(c + 3, c + 3), P_pos = s.P.block<3, 3>(err::kPos, err::kPos);
  EXPECT_TRUE(P_cc_att.isApprox(P_att));
  EXPECT_TRUE(P_cc_pos.isApprox(P_pos));
  EXPECT_TRUE(s.P.isApprox(s.P.transpose()));
  EXPECT_EQ(s.cloneIndex(8), 1);
  EXPECT_EQ(s.cloneIndex(9), -1);
  StateHelper::removeClone(s, 1);
  EXPECT_TRUE(s.P.isApprox(P1));
  StateHelper::removeClone(s, 0);
  EXPECT_EQ(s.dim(), 15);
  EXPECT_TRUE(s.clones.empty());
}

TEST(StateHelper, NavAndInvariantCovariancesRoundTrip) {
  const FilterState s = sampleState();
  const Matrix9d P_nav = StateHelper::navCovariance(s.imu, s.P);
  const Matrix9d P_inv = StateHelper::invariantCovariance(s.imu, P_nav);
  EXPECT_TRUE(P_inv.isApprox(s.P.topLeftCorner<9, 9>(), 1e-12));
  // dp = rho - [p]x phi: a pure attitude error moves the world position by phi x p.
  Matrix15d P = Matrix15d::Zero();
  P(2, 2) = 1e-4;  // yaw only
  const Matrix9d Pn = StateHelper::navCovariance(s.imu, P);
  EXPECT_NEAR(Pn(6, 6), 1e-4 * s.imu.p_W.y() * s.imu.p_W.y(), 1e-12);
}

TEST(StateHelper, InitialStateUsesGivenOrDefaultVariances) {
  NavState nav;
  nav.p_W = {3.0, 0.0, 0.0};
  nav.cov_diag.segment<3>(6).setConstant(0.04);  // position given, the rest defaulted
  const FilterState s = StateHelper::initialState(nav, Eigen::Vector3d(0.01, 0.1, 0.05), 0.02, 0.2);
  const Matrix9d P_nav = StateHelper::navCovariance(s.imu, s.P);
  EXPECT_NEAR(P_nav(0, 0), 1e-4, 1e-12);
  EXPECT_NEAR(P_nav(4, 4), 1e-2, 1e-12);
  EXPECT_NEAR(P_nav(7, 7), 0.04, 1e-12);
  EXPECT_NEAR(s.P(err::kBg, err::kBg), 4e-4, 1e-15);
  EXPECT_NEAR(s.P(err::kBa + 2, err::kBa + 2), 4e-2, 1e-15);
}

TEST(StateHelper, CheckDetectsEachDivergenceReason) {
  FilterState s = sampleState();
  StateHelper::augmentClone(s, 1);  // singular but semi-definite: healthy
  EXPECT_EQ(StateHelper::check(s, 100.0), DivergenceReason::kNone);

  FilterState nan_state = s;
  nan_state.imu.p_W.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(StateHelper::check(nan_state, 100.0), DivergenceReason::kNonFiniteState);

  FilterState indefinite = s;
  indefinite.P(0, 1) = indefinite.P(1, 0) = 2.0 * std::sqrt(indefinite.P(0, 0) * indefinite.P(1, 1));
  EXPECT_EQ(StateHelper::check(indefinite, 100.0), DivergenceReason::kCovarianceNotPositive);

  FilterState wide = s;
  wide.P.block<3, 3>(err::kPos, err::kPos) += Eigen::Matrix3d::Identity() * 1e4;
  EXPECT_EQ(StateHelper::check(wide, 10.0), DivergenceReason::kCovarianceExploded);
  EXPECT_EQ(StateHelper::checkImu(wide.imu, wide.P.topLeftCorner<15, 15>(), 10.0),
            DivergenceReason::kCovarianceExploded);
  EXPECT_EQ(StateHelper::checkImu(s.imu, s.P.topLeftCorner<15, 15>(), 10.0), DivergenceReason::kNone);
}

}  // namespace
}  // namespace aerobat::estimation
