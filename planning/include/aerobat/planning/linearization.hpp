#pragma once
/// \file linearization.hpp
/// Exact Jacobians of the flat-plate dynamics, A = ∂f/∂x (16×16) and B = ∂f/∂u (16×4), by
/// forward-mode autodiff (ceres::Jet) through sim::FixedWingDynamics::derivative
/// (thesis §2.3: A(t), B(t) of the TVLQR; the transcription's defect Jacobians use the same
/// derivative). Thread safety: pure functions of a const dynamics object.

#include <Eigen/Core>

#include "aerobat/control/riccati.hpp"
#include "aerobat/control/tvlqr.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/sim/fixed_wing_dynamics.hpp"

namespace aerobat::planning {

/// ∂f/∂z for z = [x; u]: columns 0–15 are A, 16–19 are B.
using StateInputJacobian = Eigen::Matrix<double, core::kStateDim, core::kStateDim + core::kInputDim>;

/// A = ∂f/∂x and B = ∂f/∂u at (x, u) (no wind); `f` (optional) receives f(x, u).
void linearize(const sim::FixedWingDynamics& dynamics, const core::StateVector& x, const core::InputVector& u,
               control::StateMatrix& A, control::InputMatrix& B, core::StateVector* f = nullptr);

/// f(x, u) and F = [A B] in one autodiff pass.
void derivativeAndJacobian(const sim::FixedWingDynamics& dynamics, const core::StateVector& x,
                           const core::InputVector& u, core::StateVector& f, StateInputJacobian& F);

/// The linearisation callable TvlqrSolver takes; `dynamics` must outlive it.
[[nodiscard]] control::Linearization makeLinearization(const sim::FixedWingDynamics& dynamics);

}  // namespace aerobat::planning
