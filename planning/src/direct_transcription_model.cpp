#include "direct_transcription_model.hpp"

#include <algorithm>
#include <cmath>

namespace aerobat::planning::detail {

HermiteSimpsonModel::HermiteSimpsonModel(const model::FixedWingDynamics& dynamics, int intervals)
    : dynamics_(dynamics),
      intervals_(intervals),
      knots_(static_cast<std::size_t>(intervals) + 1),
      intervals_eval_(static_cast<std::size_t>(intervals)) {}

void HermiteSimpsonModel::evaluate(const std::vector<KnotVector>& z, double h, bool jacobians) {
  for (int k = 0; k <= intervals_; ++k) {
    const KnotVector& zk = z[static_cast<std::size_t>(k)];
    KnotEval& e = knots_[static_cast<std::size_t>(k)];
    if (jacobians) {
      model::derivativeAndJacobian(dynamics_, zk.head<kX>(), zk.tail<kU>(), e.f, e.F);
    } else {
      e.f = dynamics_.derivative<double>(zk.head<kX>(), zk.tail<kU>());
    }
  }
  for (int k = 0; k < intervals_; ++k) {
    const KnotVector& z0 = z[static_cast<std::size_t>(k)];
    const KnotVector& z1 = z[static_cast<std::size_t>(k) + 1];
    const KnotEval& a = knots_[static_cast<std::size_t>(k)];
    const KnotEval& b = knots_[static_cast<std::size_t>(k) + 1];
    IntervalEval& e = intervals_eval_[static_cast<std::size_t>(k)];
    e.xc = 0.5 * (z0.head<kX>() + z1.head<kX>()) + (h / 8.0) * (a.f - b.f);  // thesis eq. 4.2
    e.uc = 0.5 * (z0.tail<kU>() + z1.tail<kU>());
    Jac Fc;
    if (jacobians) {
      model::derivativeAndJacobian(dynamics_, e.xc, e.uc, e.fc, Fc);
    } else {
      e.fc = dynamics_.derivative<double>(e.xc, e.uc);
    }
    e.defect = z0.head<kX>() - z1.head<kX>() + (h / 6.0) * (a.f + 4.0 * e.fc + b.f);  // eq. 4.1
    if (!jacobians) continue;

    // ∂x_c/∂z_k = ½[I 0] + h/8 F_k,  ∂x_c/∂z_{k+1} = ½[I 0] − h/8 F_{k+1},  ∂x_c/∂h = (f_k − f_{k+1})/8.
    e.dxc_dzk = (h / 8.0) * a.F;
    e.dxc_dzk1 = (-h / 8.0) * b.F;
    e.dxc_dzk.leftCols<kX>().diagonal().array() += 0.5;
    e.dxc_dzk1.leftCols<kX>().diagonal().array() += 0.5;
    e.dxc_dh = (a.f - b.f) / 8.0;
    // ∂f_c/∂z = A_c ∂x_c/∂z + B_c ∂u_c/∂z with ∂u_c/∂z_k = ∂u_c/∂z_{k+1} = ½[0 I].
    const auto Ac = Fc.leftCols<kX>();
    const auto Bc = Fc.rightCols<kU>();
    Jac dfc_dzk = Ac * e.dxc_dzk;
    Jac dfc_dzk1 = Ac * e.dxc_dzk1;
    dfc_dzk.rightCols<kU>() += 0.5 * Bc;
    dfc_dzk1.rightCols<kU>() += 0.5 * Bc;
    const core::StateVector dfc_dh = Ac * e.dxc_dh;
    e.dd_dzk = (h / 6.0) * (a.F + 4.0 * dfc_dzk);
    e.dd_dzk1 = (h / 6.0) * (b.F + 4.0 * dfc_dzk1);
    e.dd_dzk.leftCols<kX>().diagonal().array() += 1.0;
    e.dd_dzk1.leftCols<kX>().diagonal().array() -= 1.0;
    e.dd_dh = (a.f + 4.0 * e.fc + b.f) / 6.0 + (4.0 * h / 6.0) * dfc_dh;
  }
}

double ObstacleModel::wall(const Eigen::Vector3d& p_W, Eigen::Vector2d* grad) const {
  if (field == nullptr) {
    grad->setZero();
    return 1e6;
  }
  return field->distanceAndGradient(p_W.head<2>(), grad) - radius_m;
}

ConstraintMeasure measureConstraints(const HermiteSimpsonModel& model, const std::vector<KnotVector>& z,
                                     const ObstacleModel& obstacles, const BoundModel& bounds,
                                     const core::StateVector& inv_defect_scale) {
  ConstraintMeasure m;
  Eigen::Vector2d grad;
  auto violate = [&m](double g) {
    if (!(g >= -m.max_violation_m)) m.max_violation_m = std::isfinite(g) ? -g : 1e9;
  };
  for (int k = 0; k < model.intervals(); ++k) {
    const IntervalEval& e = model.interval(k);
    const double d = e.defect.cwiseProduct(inv_defect_scale).cwiseAbs().maxCoeff();
    m.max_defect = std::isfinite(d) ? std::max(m.max_defect, d) : 1e9;
    const Eigen::Vector3d pc = core::position(e.xc);
    violate(obstacles.wall(pc, &grad));
    violate(pc.z() - obstacles.z_low_m);
    violate(obstacles.z_high_m - pc.z());
  }
  for (int k = 1; k <= model.intervals(); ++k) {
    violate(obstacles.wall(z[static_cast<std::size_t>(k)].head<3>(), &grad));
  }
  for (std::size_t k = 0; k < z.size(); ++k) {
    const KnotVector over = (z[k] - bounds.upper[k]).cwiseMax(bounds.lower[k] - z[k]).cwiseMax(0.0);
    const double b = over.cwiseProduct(bounds.inv_scale).maxCoeff();
    m.max_bound = std::isfinite(b) ? std::max(m.max_bound, b) : 1e9;
  }
  return m;
}

}  // namespace aerobat::planning::detail
