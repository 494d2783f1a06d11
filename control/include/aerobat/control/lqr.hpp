#pragma once
/// \file lqr.hpp
/// Infinite-horizon LQR: the stabilising solution S of the continuous algebraic Riccati
/// equation AᵀS + SA − S B R⁻¹ Bᵀ S + Q = 0 and the gain K = −R⁻¹ Bᵀ S (u = K (x − x0) + u0,
/// the sign convention of TvlqrPolicy). Used for the level-flight hold and as the reference
/// the TVLQR gains converge to far from the final time on a trim trajectory.
///
/// Method: the matrix sign function of the Hamiltonian H = [A, −BR⁻¹Bᵀ; −Q, −Aᵀ] by scaled
/// Newton iteration Z ← (cZ + (cZ)⁻¹)/2, c = |det Z|^(−1/2n) (Roberts 1971; Byers 1987). The
/// stable invariant subspace [I; S] satisfies (sign(H) + I)[I; S] = 0, solved for S in the
/// least-squares sense. It needs (A, B) stabilisable and no Hamiltonian eigenvalue on the
/// imaginary axis; otherwise (or if the iteration does not converge) success = false.
/// Thread safety: pure functions.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "aerobat/control/riccati.hpp"

namespace aerobat::control {

template <int NX, int NU>
struct LqrSolution {
  bool success = false;
  SquareMatrix<NX> S = SquareMatrix<NX>::Zero();                        ///< cost-to-go
  Eigen::Matrix<double, NU, NX> K = Eigen::Matrix<double, NU, NX>::Zero();  ///< u = K dx
  double care_residual = 0.0;  ///< max |AᵀS + SA − SBR⁻¹BᵀS + Q| relative to max |Q|
  int iterations = 0;          ///< sign-function Newton iterations
};

/// Solve the CARE for (A, B, Q, R); Q symmetric ≥ 0, R symmetric > 0.
template <int NX, int NU>
LqrSolution<NX, NU> solveLqr(const SquareMatrix<NX>& A, const InputJacobian<NX, NU>& B, const SquareMatrix<NX>& Q,
                             const SquareMatrix<NU>& R, int max_iterations = 100, double tolerance = 1e-12) {
  constexpr int N2 = 2 * NX;
  using Ham = Eigen::Matrix<double, N2, N2>;
  LqrSolution<NX, NU> out;
  const SquareMatrix<NU> R_inv = R.inverse();
  Ham Z;
  Z.template topLeftCorner<NX, NX>() = A;
  Z.template topRightCorner<NX, NX>() = -B * R_inv * B.transpose();
  Z.template bottomLeftCorner<NX, NX>() = -Q;
  Z.template bottomRightCorner<NX, NX>() = -A.transpose();

  bool converged = false;
  for (int it = 0; it < max_iterations && !converged; ++it) {
    const Eigen::PartialPivLU<Ham> lu(Z);
    // Determinant scaling from the LU factors (log form: the determinant itself overflows).
    double log_det = 0.0;
    for (int i = 0; i < N2; ++i) log_det += std::log(std::abs(lu.matrixLU()(i, i)));
    if (!std::isfinite(log_det)) return out;  // singular: eigenvalue at 0 (on the imaginary axis)
    const double c = std::exp(-log_det / N2);
    const Ham next = 0.5 * (c * Z + lu.inverse() / c);
    const double change = (next - Z).cwiseAbs().colwise().sum().maxCoeff();
    const double size = next.cwiseAbs().colwise().sum().maxCoeff();
    Z = next;
    out.iterations = it + 1;
    converged = change <= tolerance * size || (change <= 1e-9 * size && it > 40);
    if (!Z.allFinite()) return out;
  }
  if (!converged) return out;

  Eigen::Matrix<double, N2, NX> lhs;
  Eigen::Matrix<double, N2, NX> rhs;
  lhs.template topRows<NX>() = Z.template topRightCorner<NX, NX>();
  lhs.template bottomRows<NX>() = Z.template bottomRightCorner<NX, NX>() + SquareMatrix<NX>::Identity();
  rhs.template topRows<NX>() = -(Z.template topLeftCorner<NX, NX>() + SquareMatrix<NX>::Identity());
  rhs.template bottomRows<NX>() = -Z.template bottomLeftCorner<NX, NX>();
  const SquareMatrix<NX> S = lhs.colPivHouseholderQr().solve(rhs);
  out.S = 0.5 * (S + S.transpose());
  out.K = riccatiGain<NX, NU>(out.S, B, R_inv);
  const SquareMatrix<NX> res = riccatiRhs<NX, NU>(out.S, A, B, R_inv, Q);
  const double q_scale = std::max(Q.cwiseAbs().maxCoeff(), 1e-300);
  out.care_residual = res.cwiseAbs().maxCoeff() / q_scale;
  out.success = out.S.allFinite() && out.care_residual < 1e-6;
  return out;
}

/// The 16-state model's LQR gain (thesis weights by default in TvlqrOptions), compiled once.
[[nodiscard]] LqrSolution<core::kStateDim, core::kInputDim> lqrGain(const StateMatrix& A, const InputMatrix& B,
                                                                    const StateMatrix& Q,
                                                                    const Eigen::Matrix4d& R);

}  // namespace aerobat::control
