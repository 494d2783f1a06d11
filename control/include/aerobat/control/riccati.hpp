#pragma once
/// \file riccati.hpp
/// The differential Riccati equation of LQR / TVLQR (thesis eq. 4.4)
///   −Ṡ = AᵀS + SA − S B R⁻¹ Bᵀ S + Q,
/// and one classical RK4 step of it backwards in time. Templated on the dimensions so the
/// 16-state model runs on fixed-size Eigen matrices (no allocation) and tests can use small
/// systems with known solutions.
/// Thread safety: pure functions.

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::control {

template <int NX>
using SquareMatrix = Eigen::Matrix<double, NX, NX>;
template <int NX, int NU>
using InputJacobian = Eigen::Matrix<double, NX, NU>;

/// ∂f/∂x and ∂f/∂u of the 16-state model.
using StateMatrix = SquareMatrix<core::kStateDim>;
using InputMatrix = InputJacobian<core::kStateDim, core::kInputDim>;

/// −Ṡ: the right-hand side of eq. 4.4, with R⁻¹ passed in (it is constant).
template <int NX, int NU>
SquareMatrix<NX> riccatiRhs(const SquareMatrix<NX>& S, const SquareMatrix<NX>& A, const InputJacobian<NX, NU>& B,
                            const SquareMatrix<NU>& R_inv, const SquareMatrix<NX>& Q) {
  const Eigen::Matrix<double, NU, NX> BtS = B.transpose() * S;
  const SquareMatrix<NX> AtS = A.transpose() * S;
  return AtS + AtS.transpose() - BtS.transpose() * R_inv * BtS + Q;
}

/// S(t − dt) from S(t) by one RK4 step of eq. 4.4 backwards in time. A_*, B_* are the
/// linearisation at t (end), t − dt/2 (mid) and t − dt (start). The result is symmetrised
/// (round-off would otherwise break the symmetry slowly over many steps).
template <int NX, int NU>
SquareMatrix<NX> riccatiStepBackward(const SquareMatrix<NX>& S, double dt, const SquareMatrix<NX>& A_end,
                                     const InputJacobian<NX, NU>& B_end, const SquareMatrix<NX>& A_mid,
                                     const InputJacobian<NX, NU>& B_mid, const SquareMatrix<NX>& A_start,
                                     const InputJacobian<NX, NU>& B_start, const SquareMatrix<NU>& R_inv,
                                     const SquareMatrix<NX>& Q) {
  // In reversed time τ = T − t, dS/dτ = riccatiRhs.
  const SquareMatrix<NX> k1 = riccatiRhs<NX, NU>(S, A_end, B_end, R_inv, Q);
  const SquareMatrix<NX> k2 = riccatiRhs<NX, NU>(S + 0.5 * dt * k1, A_mid, B_mid, R_inv, Q);
  const SquareMatrix<NX> k3 = riccatiRhs<NX, NU>(S + 0.5 * dt * k2, A_mid, B_mid, R_inv, Q);
  const SquareMatrix<NX> k4 = riccatiRhs<NX, NU>(S + dt * k3, A_start, B_start, R_inv, Q);
  const SquareMatrix<NX> next = S + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return 0.5 * (next + next.transpose());
}

/// The LQR gain for cost-to-go S: K = −R⁻¹ Bᵀ S, so that u = K (x − x0) + u0 (eq. 4.3).
template <int NX, int NU>
Eigen::Matrix<double, NU, NX> riccatiGain(const SquareMatrix<NX>& S, const InputJacobian<NX, NU>& B,
                                          const SquareMatrix<NU>& R_inv) {
  return -R_inv * (B.transpose() * S);
}

}  // namespace aerobat::control
