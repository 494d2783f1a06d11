#pragma once
/// \file direct_transcription_model.hpp (internal)
/// The Hermite–Simpson collocation model of one transcription (thesis eq. 4.1–4.2) evaluated
/// at a point of the decision variables z_k = [x_k; u_k] (k = 0..N) and h, with its exact
/// Jacobians by the chain rule on the knot and collocation-point Jacobians [A B]:
///   x_c = (x_k + x_{k+1})/2 + h (f_k − f_{k+1})/8,   u_c = (u_k + u_{k+1})/2
///   d_k = x_k − x_{k+1} + h/6 (f_k + 4 f_c + f_{k+1})
/// One evaluation costs N + 1 knot and N collocation autodiff passes, shared by every
/// residual (the Ceres EvaluationCallback calls evaluate() once per point).

#include <vector>

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/linearization.hpp"

namespace aerobat::planning::detail {

inline constexpr int kX = core::kStateDim;
inline constexpr int kU = core::kInputDim;
inline constexpr int kZ = kX + kU;

using KnotVector = Eigen::Matrix<double, kZ, 1>;
using Jac = model::StateInputJacobian;  // 16 × 20

struct KnotEval {
  core::StateVector f;
  Jac F;  ///< [A B] at the knot (only after a Jacobian evaluation)
};

struct IntervalEval {
  core::StateVector xc;
  core::InputVector uc;
  core::StateVector fc;
  core::StateVector defect;
  // Jacobians (only after a Jacobian evaluation):
  Jac dxc_dzk, dxc_dzk1;
  core::StateVector dxc_dh;
  Jac dd_dzk, dd_dzk1;
  core::StateVector dd_dh;
};

class HermiteSimpsonModel {
 public:
  HermiteSimpsonModel(const model::FixedWingDynamics& dynamics, int intervals);

  /// Evaluate at (z, h); z.size() == intervals + 1.
  void evaluate(const std::vector<KnotVector>& z, double h, bool jacobians);

  [[nodiscard]] int intervals() const noexcept { return intervals_; }
  [[nodiscard]] const KnotEval& knot(int k) const { return knots_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const IntervalEval& interval(int k) const { return intervals_eval_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const model::FixedWingDynamics& dynamics() const noexcept { return dynamics_; }

 private:
  const model::FixedWingDynamics& dynamics_;
  int intervals_;
  std::vector<KnotEval> knots_;
  std::vector<IntervalEval> intervals_eval_;
};

/// The inequality constraints g ≥ 0 on positions: wall clearance d(p) − r, floor and ceiling.
struct ObstacleModel {
  const mapping::DistanceField2D* field = nullptr;  ///< null: no walls
  double radius_m = 0.0;
  double z_low_m = 0.0;   ///< floor + r
  double z_high_m = 0.0;  ///< ceiling − r

  /// d(p) − r and its gradient in (x, y); +large without a field.
  double wall(const Eigen::Vector3d& p_W, Eigen::Vector2d* grad) const;
};

/// Soft bounds lower_k ≤ z_k ≤ upper_k (state and input bounds, boxes) as inequalities,
/// in units of `inv_scale` (the defect scale for states).
struct BoundModel {
  std::vector<KnotVector> lower;
  std::vector<KnotVector> upper;
  KnotVector inv_scale = KnotVector::Ones();
};

/// Largest scaled defect, largest scaled bound / box violation and largest obstacle / floor /
/// ceiling violation (m) of an evaluated model.
struct ConstraintMeasure {
  double max_defect = 0.0;
  double max_bound = 0.0;
  double max_violation_m = 0.0;
};

/// Knot 0 is exempt from the wall constraint (the start is what it is; its box is fixed);
/// knots' floor and ceiling are parameter bounds, so only collocation points are checked.
ConstraintMeasure measureConstraints(const HermiteSimpsonModel& model, const std::vector<KnotVector>& z,
                                     const ObstacleModel& obstacles, const BoundModel& bounds,
                                     const core::StateVector& inv_defect_scale);

}  // namespace aerobat::planning::detail
