#pragma once
/// \file linearization.hpp
/// Exact Jacobians of the flat-plate dynamics, A = ∂f/∂x (16×16) and B = ∂f/∂u (16×4), by
/// forward-mode autodiff (ceres::Jet) through model::FixedWingDynamics::derivative
/// (thesis §2.3: A(t), B(t) of the TVLQR; the transcription's defect Jacobians use the same
/// derivative). Thread safety: pure functions of a const dynamics object.

#include <functional>

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"

namespace aerobat::model {

/// ∂f/∂x and ∂f/∂u of the 16-state model.
using StateMatrix = Eigen::Matrix<double, core::kStateDim, core::kStateDim>;
using InputMatrix = Eigen::Matrix<double, core::kStateDim, core::kInputDim>;
/// ∂f/∂z for z = [x; u]: columns 0–15 are A, 16–19 are B.
using StateInputJacobian = Eigen::Matrix<double, core::kStateDim, core::kStateDim + core::kInputDim>;

/// A(x, u), B(x, u) of the dynamics at one state and input (what control::TvlqrSolver takes).
using Linearization =
    std::function<void(const core::StateVector& x, const core::InputVector& u, StateMatrix& A, InputMatrix& B)>;

/// A = ∂f/∂x and B = ∂f/∂u at (x, u) (no wind); `f` (optional) receives f(x, u).
void linearize(const FixedWingDynamics& dynamics, const core::StateVector& x, const core::InputVector& u,
               StateMatrix& A, InputMatrix& B, core::StateVector* f = nullptr);

/// f(x, u) and F = [A B] in one autodiff pass.
void derivativeAndJacobian(const FixedWingDynamics& dynamics, const core::StateVector& x,
                           const core::InputVector& u, core::StateVector& f, StateInputJacobian& F);

/// The linearisation callable TvlqrSolver takes; `dynamics` must outlive it.
[[nodiscard]] Linearization makeLinearization(const FixedWingDynamics& dynamics);

}  // namespace aerobat::model
