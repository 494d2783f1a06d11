#pragma once
/// \file direct_transcription_costs.hpp (internal)
/// The Ceres residual blocks of the direct transcription's augmented Lagrangian. Equality
/// constraints c (HS defects, scaled) give sqrt(μ) c + λ / sqrt(μ); inequalities g ≥ 0
/// (obstacles, floor, ceiling, soft bounds; scaled) give sqrt(μ) max(0, λ/μ − g), so that the
/// sum of squares is the augmented Lagrangian of the zero-cost problem up to a constant.
/// Every block reads the model evaluated once per point by the EvaluationCallback.

#include <cmath>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "aerobat/planning/visibility_cost.hpp"
#include "direct_transcription_model.hpp"

namespace aerobat::planning::detail {

/// Multipliers and penalty of the augmented Lagrangian (constraints in scaled units).
struct AlState {
  double mu = 1.0;
  std::vector<core::StateVector> defect;     ///< per interval
  std::vector<Eigen::Vector3d> collocation;  ///< wall, floor, ceiling per interval (λ ≥ 0)
  std::vector<double> knot_wall;             ///< per knot (λ ≥ 0; knot 0 unused)
  std::vector<KnotVector> bound_upper;       ///< per knot, z ≤ upper (λ ≥ 0)
  std::vector<KnotVector> bound_lower;       ///< per knot, z ≥ lower (λ ≥ 0)

  void reset(int n, double mu0) {
    const auto knots = static_cast<std::size_t>(n) + 1;
    mu = mu0;
    defect.assign(knots - 1, core::StateVector::Zero());
    collocation.assign(knots - 1, Eigen::Vector3d::Zero());
    knot_wall.assign(knots, 0.0);
    bound_upper.assign(knots, KnotVector::Zero());
    bound_lower.assign(knots, KnotVector::Zero());
  }
};

/// The features of eq. 5.2 for the current solve. `active` switches the visibility residuals
/// on (cost steps) or to zero with zero Jacobian (the feasibility phase and restorations, which
/// then pose exactly the zero-cost problem).
struct VisibilityModel {
  bool active = false;
  VisibilityCost cost{{}, VisibilityOptions{}};  ///< the solve's features (at most max_features) and shape
};

/// What the cost functions read.
struct Shared {
  const HermiteSimpsonModel* model = nullptr;
  const ObstacleModel* obstacles = nullptr;
  const BoundModel* bounds = nullptr;
  const AlState* al = nullptr;
  core::StateVector inv_scale = core::StateVector::Ones();  ///< defects
  double inv_obstacle_scale = 1.0;
  double hinge_eps = 0.0;  ///< rounding of the inequality residuals (scaled units)
  const VisibilityModel* visibility = nullptr;  ///< null when the cost is off
};

/// AL residual of g ≥ 0: sqrt(μ) max(0, t), t = λ/μ − g, with the kink rounded off as
/// sqrt(μ) (t + sqrt(t² + ε²)) / 2 (ε = 0: the exact hinge). Gauss–Newton models an exact
/// hinge as flat until it activates, so steps that cross the kink fail and the trust region
/// collapses; the rounded one is seen coming. Feasibility is judged on g itself, never on
/// this residual. `dr_dg` receives ∂r/∂g.
inline double hinge(double g, double lambda, double mu, double eps, double& dr_dg) {
  const double t = lambda / mu - g;
  const double sq = std::sqrt(mu);
  if (std::isnan(t)) {
    dr_dg = -sq;
    return t;
  }
  if (eps <= 0.0 || std::abs(t) > 1e3 * eps) {  // far from the kink (and ±inf for absent bounds)
    dr_dg = t > 0.0 ? -sq : 0.0;
    return t > 0.0 ? sq * t : 0.0;
  }
  const double root = std::sqrt(t * t + eps * eps);
  dr_dg = -sq * 0.5 * (1.0 + t / root);
  return sq * 0.5 * (t + root);
}

using RowJac = Eigen::Matrix<double, kX, kZ, Eigen::RowMajor>;
using RowJac3 = Eigen::Matrix<double, 3, kZ, Eigen::RowMajor>;

/// HS defect of interval k (16 residuals) on z_k, z_{k+1}, h (thesis eq. 4.1).
class DefectCost final : public ceres::SizedCostFunction<kX, kZ, kZ, 1> {
 public:
  DefectCost(const Shared* s, int k) : s_(s), k_(k) {}
  bool Evaluate(double const* const* /*params*/, double* residuals, double** jacobians) const override {
    const IntervalEval& e = s_->model->interval(k_);
    const double sq = std::sqrt(s_->al->mu);
    Eigen::Map<core::StateVector> r(residuals);
    r = sq * e.defect.cwiseProduct(s_->inv_scale) + s_->al->defect[static_cast<std::size_t>(k_)] / sq;
    if (jacobians != nullptr) {
      const core::StateVector w = sq * s_->inv_scale;
      if (jacobians[0] != nullptr) {
        Eigen::Map<RowJac> J0(jacobians[0]);
        J0 = w.asDiagonal() * e.dd_dzk;
      }
      if (jacobians[1] != nullptr) {
        Eigen::Map<RowJac> J1(jacobians[1]);
        J1 = w.asDiagonal() * e.dd_dzk1;
      }
      if (jacobians[2] != nullptr) {
        Eigen::Map<core::StateVector> J2(jacobians[2]);
        J2 = w.cwiseProduct(e.dd_dh);
      }
    }
    return r.allFinite();
  }

 private:
  const Shared* s_;
  int k_;
};

/// Wall, floor and ceiling at the collocation point of interval k (3 residuals).
class CollocationCost final : public ceres::SizedCostFunction<3, kZ, kZ, 1> {
 public:
  CollocationCost(const Shared* s, int k) : s_(s), k_(k) {}
  bool Evaluate(double const* const* /*params*/, double* residuals, double** jacobians) const override {
    const IntervalEval& e = s_->model->interval(k_);
    const ObstacleModel& ob = *s_->obstacles;
    const double mu = s_->al->mu;
    const double sc = s_->inv_obstacle_scale;
    const Eigen::Vector3d& lam = s_->al->collocation[static_cast<std::size_t>(k_)];
    const Eigen::Vector3d p = core::position(e.xc);
    Eigen::Vector2d grad;
    const double g[3] = {ob.wall(p, &grad) * sc, (p.z() - ob.z_low_m) * sc, (ob.z_high_m - p.z()) * sc};
    double dr_dg[3];
    for (int i = 0; i < 3; ++i) residuals[i] = hinge(g[i], lam[i], mu, s_->hinge_eps, dr_dg[i]);
    if (jacobians != nullptr) {
      // Rows of ∂g/∂(x_c position): wall (∇d, 0), floor (0, 0, 1), ceiling (0, 0, −1).
      Eigen::Matrix3d dg_dp;
      dg_dp << grad.x(), grad.y(), 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0;
      Eigen::Vector3d w;
      for (int i = 0; i < 3; ++i) w[i] = dr_dg[i] * sc;
      const Eigen::Matrix3d M = w.asDiagonal() * dg_dp;
      if (jacobians[0] != nullptr) {
        Eigen::Map<RowJac3> J0(jacobians[0]);
        J0 = M * e.dxc_dzk.topRows<3>();
      }
      if (jacobians[1] != nullptr) {
        Eigen::Map<RowJac3> J1(jacobians[1]);
        J1 = M * e.dxc_dzk1.topRows<3>();
      }
      if (jacobians[2] != nullptr) {
        Eigen::Map<Eigen::Vector3d> J2(jacobians[2]);
        J2 = M * core::position(e.dxc_dh);
      }
    }
    return std::isfinite(residuals[0]) && std::isfinite(residuals[1]) && std::isfinite(residuals[2]);
  }

 private:
  const Shared* s_;
  int k_;
};

/// Wall clearance of knot k ≥ 1 (1 residual) on z_k.
class KnotWallCost final : public ceres::SizedCostFunction<1, kZ> {
 public:
  KnotWallCost(const Shared* s, int k) : s_(s), k_(k) {}
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double mu = s_->al->mu;
    const double sc = s_->inv_obstacle_scale;
    const Eigen::Vector3d p(params[0][0], params[0][1], params[0][2]);
    Eigen::Vector2d grad;
    double dr_dg = 0.0;
    residuals[0] = hinge(s_->obstacles->wall(p, &grad) * sc, s_->al->knot_wall[static_cast<std::size_t>(k_)], mu,
                         s_->hinge_eps, dr_dg);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<KnotVector> J(jacobians[0]);
      J.setZero();
      J.head<2>() = dr_dg * sc * grad;
    }
    return std::isfinite(residuals[0]);
  }

 private:
  const Shared* s_;
  int k_;
};

/// Soft bounds of knot k: 2 × 20 one-sided residuals (upper, lower), scaled.
class BoundCost final : public ceres::SizedCostFunction<2 * kZ, kZ> {
 public:
  BoundCost(const Shared* s, int k) : s_(s), k_(static_cast<std::size_t>(k)) {}
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double mu = s_->al->mu;
    const BoundModel& b = *s_->bounds;
    double* J = (jacobians != nullptr) ? jacobians[0] : nullptr;
    if (J != nullptr) std::fill(J, J + 2 * kZ * kZ, 0.0);
    for (int i = 0; i < kZ; ++i) {
      const double w = b.inv_scale[i];
      const double z = params[0][i];
      double dr_dg = 0.0;
      residuals[2 * i] = hinge((b.upper[k_][i] - z) * w, s_->al->bound_upper[k_][i], mu, s_->hinge_eps, dr_dg);
      if (J != nullptr) J[(2 * i) * kZ + i] = -dr_dg * w;
      residuals[2 * i + 1] = hinge((z - b.lower[k_][i]) * w, s_->al->bound_lower[k_][i], mu, s_->hinge_eps, dr_dg);
      if (J != nullptr) J[(2 * i + 1) * kZ + i] = dr_dg * w;
    }
    return true;
  }

 private:
  const Shared* s_;
  std::size_t k_;
};

/// The visibility residuals of knot k ≥ 1 (eq. 5.2 in least-squares form, visibility_cost.hpp):
/// one per feature slot, r_i = √(2w) sin(aθ_i/2) inside the cone and √(2w) outside; slots past
/// the solve's features, and every slot while the model is inactive, are 0 with zero Jacobian.
/// Only r_W and ψ enter: the Jacobian is taken with a 4-wide Jet over (x, y, z, ψ).
class VisibilityKnotCost final : public ceres::CostFunction {
 public:
  VisibilityKnotCost(const Shared* s, int slots) : s_(s) {
    set_num_residuals(slots);
    mutable_parameter_block_sizes()->push_back(kZ);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    using Jet = ceres::Jet<double, 4>;
    const VisibilityModel& v = *s_->visibility;
    const int slots = num_residuals();
    double* J = (jacobians != nullptr) ? jacobians[0] : nullptr;
    std::fill(residuals, residuals + slots, 0.0);
    if (J != nullptr) std::fill(J, J + static_cast<std::ptrdiff_t>(slots) * kZ, 0.0);
    if (!v.active) return true;
    const double* z = params[0];
    const Jet p[3] = {Jet(z[core::sx::kPos], 0), Jet(z[core::sx::kPos + 1], 1), Jet(z[core::sx::kPos + 2], 2)};
    const Jet yaw(z[core::sx::kEuler + 2], 3);
    const auto& features = v.cost.features();
    const int n = std::min(slots, static_cast<int>(features.size()));
    for (int i = 0; i < n; ++i) {
      const Jet r = visibilityResidual(p, yaw, features[static_cast<std::size_t>(i)], v.cost.shape());
      residuals[i] = r.a;
      if (J != nullptr) {
        double* row = J + static_cast<std::ptrdiff_t>(i) * kZ;
        for (int c = 0; c < 3; ++c) row[core::sx::kPos + c] = r.v[c];
        row[core::sx::kEuler + 2] = r.v[3];
      }
    }
    return true;
  }

 private:
  const Shared* s_;
};

}  // namespace aerobat::planning::detail
