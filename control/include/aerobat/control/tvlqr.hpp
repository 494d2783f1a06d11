#pragma once
/// \file tvlqr.hpp
/// TVLQR gain computation (thesis §2.3, §4.4, eq. 4.3–4.4): along a nominal trajectory
/// x0(t), u0(t) with A(t) = ∂f/∂x, B(t) = ∂f/∂u at (x0(t), u0(t)), integrate
///   −Ṡ = AᵀS + SA − S B R⁻¹ Bᵀ S + Q,   S(T) = Q_f
/// backwards from T to 0 with classical RK4 and sample K(t) = −R⁻¹ B(t)ᵀ S(t) on a uniform grid
/// into a TvlqrPolicy (u = K (x − x0) + u0, the sign convention of TvlqrPolicy::evaluate; its
/// state error wraps the Euler angles, the linearisation does not need to know).
///
/// The linearisation is a callable so that control stays free of the dynamics model: planning
/// passes one built on model::FixedWingDynamics (model/linearization.hpp), whose matrix types
/// are the same Eigen types as StateMatrix / InputMatrix here.

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "aerobat/control/riccati.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/core/trajectory.hpp"

namespace aerobat::control {

using StateWeights = Eigen::Matrix<double, core::kStateDim, 1>;
using InputWeights = Eigen::Matrix<double, core::kInputDim, 1>;

/// A(x, u), B(x, u) of the dynamics at one state and input.
using Linearization =
    std::function<void(const core::StateVector& x, const core::InputVector& u, StateMatrix& A, InputMatrix& B)>;

/// Weights (thesis §5.2.2: diag Q = 10·1₁₆, R = 1₄, Q_f = 1₁₆) and integration grid.
struct TvlqrOptions {
  StateWeights Q_diag = StateWeights::Constant(10.0);
  InputWeights R_diag = InputWeights::Constant(1.0);
  StateWeights Qf_diag = StateWeights::Constant(1.0);
  double step_s = 0.01;     ///< RK4 step of the backward integration (upper bound; the grid divides T)
  double gain_dt_s = 0.01;  ///< spacing of the gain samples (upper bound; the grid divides T)

  /// Read `Q`, `R`, `Qf` (16 / 4 / 16 numbers), `riccati_step_s`, `gain_dt_s` from the
  /// mission's `control:` node; other keys (rate_hz, ...) are left to their readers.
  static TvlqrOptions fromConfig(const core::ConfigNode& control);
  /// Check the invariants fromConfig establishes; throws core::ConfigError naming the field.
  void validate() const;
  [[nodiscard]] std::string describe() const;
};

struct TvlqrStats {
  int linearizations = 0;  ///< calls of the linearisation
  int steps = 0;           ///< RK4 steps
  double max_gain = 0.0;   ///< largest |K_ij| over the samples
};

struct TvlqrResult {
  bool ok = false;     ///< false: empty or zero-length nominal, or S became non-finite
  TvlqrPolicy policy;  ///< valid() when ok
  TvlqrStats stats;
};

/// Plain algorithm class; solve() is const and allocates only the policy's gain vector.
class TvlqrSolver {
 public:
  explicit TvlqrSolver(const TvlqrOptions& options);

  /// Gains along `nominal` (≥ 2 knots, positive h). `seq` is copied into the policy.
  [[nodiscard]] TvlqrResult solve(const core::Trajectory& nominal, const Linearization& linearize,
                                  std::uint64_t seq = 0) const;

  [[nodiscard]] const TvlqrOptions& options() const noexcept { return options_; }

 private:
  TvlqrOptions options_;
  StateMatrix Q_;
  StateMatrix Qf_;
  Eigen::Matrix4d R_inv_;
};

}  // namespace aerobat::control
