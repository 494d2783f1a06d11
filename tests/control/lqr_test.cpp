#include "aerobat/control/lqr.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace aerobat::control {
namespace {

TEST(Lqr, DoubleIntegratorMatchesTheClosedForm) {
  // x = [p, v], u = a, Q = diag(q1, q2), R = r: S and K in closed form.
  SquareMatrix<2> A;
  A << 0, 1, 0, 0;
  InputJacobian<2, 1> B(0, 1);
  const double q1 = 4.0, q2 = 1.0, r = 0.5;
  SquareMatrix<2> Q = SquareMatrix<2>::Zero();
  Q(0, 0) = q1;
  Q(1, 1) = q2;
  SquareMatrix<1> R;
  R << r;
  const LqrSolution<2, 1> sol = solveLqr<2, 1>(A, B, Q, R);
  ASSERT_TRUE(sol.success);
  // CARE: s12 = sqrt(q1 r), s22 = sqrt(r (q2 + 2 s12)), s11 = s12 s22 / r.
  const double s12 = std::sqrt(q1 * r);
  const double s22 = std::sqrt(r * (q2 + 2.0 * s12));
  const double s11 = s12 * s22 / r;
  EXPECT_NEAR(sol.S(0, 0), s11, 1e-9);
  EXPECT_NEAR(sol.S(0, 1), s12, 1e-9);
  EXPECT_NEAR(sol.S(1, 0), s12, 1e-9);
  EXPECT_NEAR(sol.S(1, 1), s22, 1e-9);
  EXPECT_NEAR(sol.K(0, 0), -s12 / r, 1e-9);
  EXPECT_NEAR(sol.K(0, 1), -s22 / r, 1e-9);
  EXPECT_LT(sol.care_residual, 1e-10);
}

TEST(Lqr, ClosedLoopIsStableForAnUnstablePlant) {
  SquareMatrix<2> A;
  A << 0.5, 1.0, 2.0, -0.3;  // eigenvalues 1.66 and -1.46
  InputJacobian<2, 1> B(0.0, 1.0);
  const LqrSolution<2, 1> sol =
      solveLqr<2, 1>(A, B, SquareMatrix<2>::Identity(), SquareMatrix<1>::Identity());
  ASSERT_TRUE(sol.success);
  const SquareMatrix<2> Acl = A + B * sol.K;  // u = K x
  const auto eig = Acl.eigenvalues();
  for (int i = 0; i < 2; ++i) EXPECT_LT(eig[i].real(), 0.0);
}

TEST(Lqr, UncontrollableUnstableModeIsReported) {
  SquareMatrix<2> A;
  A << 1.0, 0.0, 0.0, -1.0;  // mode 1 unstable and not reached by B
  InputJacobian<2, 1> B(0.0, 1.0);
  const LqrSolution<2, 1> sol =
      solveLqr<2, 1>(A, B, SquareMatrix<2>::Identity(), SquareMatrix<1>::Identity());
  EXPECT_FALSE(sol.success);
}

TEST(Lqr, RiccatiIntegratedBackwardsConvergesToTheCare) {
  SquareMatrix<2> A;
  A << 0, 1, -2, -0.5;
  InputJacobian<2, 1> B(0, 1);
  const SquareMatrix<2> Q = SquareMatrix<2>::Identity() * 3.0;
  SquareMatrix<1> R_inv;
  R_inv << 1.0 / 0.2;
  SquareMatrix<2> S = SquareMatrix<2>::Identity();
  for (int i = 0; i < 4000; ++i) S = riccatiStepBackward<2, 1>(S, 0.005, A, B, A, B, A, B, R_inv, Q);
  SquareMatrix<1> R;
  R << 0.2;
  const LqrSolution<2, 1> sol = solveLqr<2, 1>(A, B, Q, R);
  ASSERT_TRUE(sol.success);
  EXPECT_LT((S - sol.S).cwiseAbs().maxCoeff(), 1e-9 * sol.S.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace aerobat::control
