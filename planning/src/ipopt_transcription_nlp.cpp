#include "ipopt_transcription_nlp.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/jet.h>
#include <coin/IpIpoptCalculatedQuantities.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpOrigIpoptNLP.hpp>
#include <coin/IpTNLPAdapter.hpp>

namespace aerobat::planning::detail {

namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr Number kNoBound = 2e19;         // beyond Ipopt's nlp_{lower,upper}_bound_inf (±1e19): no bound
constexpr int kCollocationRows = 3;       // wall, floor, ceiling at a collocation point
constexpr int kIntervalCols = 2 * kZ + 1;  // a row over z_k, z_{k+1}, h
constexpr int kPx = core::sx::kPos;
constexpr int kYaw = core::sx::kEuler + 2;

}  // namespace

bool TranscriptionNlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) {
  n = s_.numVariables();
  m = s_.numConstraints();
  nnz_jac_g = (kX + kCollocationRows) * s_.intervals * kIntervalCols + 2 * s_.intervals;
  nnz_h_lag = 0;  // limited-memory Hessian
  style = C_STYLE;
  x_iterate_.resize(static_cast<std::size_t>(n));
  return true;
}

bool TranscriptionNlp::get_bounds_info(Index /*n*/, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) {
  const auto finite = [](double b) { return std::clamp(b, -kNoBound, kNoBound); };
  for (int k = 0; k <= s_.intervals; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    for (int i = 0; i < kZ; ++i) {
      x_l[var(k, i)] = finite(s_.bounds->lower[kk][i]);
      x_u[var(k, i)] = finite(s_.bounds->upper[kk][i]);
    }
  }
  for (int i = 0; i < kX; ++i) {
    if (s_.x0_fixed[static_cast<std::size_t>(i)]) x_l[var(0, i)] = x_u[var(0, i)] = s_.x_initial[i];
  }
  x_l[hVar()] = s_.h_lower;
  x_u[hVar()] = s_.h_upper;
  const Index defects = kX * s_.intervals;
  for (Index r = 0; r < m; ++r) {
    g_l[r] = 0.0;
    g_u[r] = r < defects ? 0.0 : kNoBound;
  }
  return true;
}

bool TranscriptionNlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                                          Index m, bool init_lambda, Number* lambda) {
  if (init_x) {
    for (int k = 0; k <= s_.intervals; ++k) {
      for (int i = 0; i < kZ; ++i) x[var(k, i)] = s_.z[static_cast<std::size_t>(k)][i];
    }
    x[hVar()] = s_.h;
  }
  if ((init_z || init_lambda) && !s_.use_multipliers) return false;
  if (init_z) {
    std::copy_n(s_.z_lower.data(), n, z_L);
    std::copy_n(s_.z_upper.data(), n, z_U);
  }
  if (init_lambda) std::copy_n(s_.lambda.data(), m, lambda);
  return true;
}

void TranscriptionNlp::load(const Number* x) {
  for (int k = 0; k <= s_.intervals; ++k) {
    for (int i = 0; i < kZ; ++i) s_.z[static_cast<std::size_t>(k)][i] = x[var(k, i)];
  }
  s_.h = x[hVar()];
}

void TranscriptionNlp::evaluateAt(const Number* x, bool new_x, bool jacobians) {
  if (new_x) evaluated_ = Evaluated::kNone;
  if (evaluated_ == Evaluated::kJacobians || (!jacobians && evaluated_ == Evaluated::kValues)) return;
  load(x);
  s_.model->evaluate(s_.z, s_.h, jacobians);
  evaluated_ = jacobians ? Evaluated::kJacobians : Evaluated::kValues;
}

Number TranscriptionNlp::objective(const Number* x, Number* grad) const {
  using Jet = ceres::Jet<double, 4>;
  const VisibilityShape& shape = s_.cost->shape();
  Number f = 0.0;
  for (int k = 1; k <= s_.intervals; ++k) {
    const Number* zk = x + var(k, 0);
    if (grad == nullptr) {
      for (const Eigen::Vector3d& l : s_.cost->features()) {
        const double r = visibilityResidual(zk + kPx, zk[kYaw], l, shape);
        f += 0.5 * r * r;
      }
      continue;
    }
    // The Jet over (x, y, z, ψ) of VisibilityKnotCost.
    const Jet p[3] = {Jet(zk[kPx], 0), Jet(zk[kPx + 1], 1), Jet(zk[kPx + 2], 2)};
    const Jet yaw(zk[kYaw], 3);
    Number* gk = grad + var(k, 0);
    for (const Eigen::Vector3d& l : s_.cost->features()) {
      const Jet r = visibilityResidual(p, yaw, l, shape);
      f += 0.5 * r.a * r.a;
      for (int c = 0; c < 3; ++c) gk[kPx + c] += r.a * r.v[c];
      gk[kYaw] += r.a * r.v[3];
    }
  }
  return f;
}

bool TranscriptionNlp::eval_f(Index /*n*/, const Number* x, bool /*new_x*/, Number& obj) {
  obj = s_.cost != nullptr ? objective(x, nullptr) : 0.0;
  return std::isfinite(obj);
}

bool TranscriptionNlp::eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad) {
  std::fill_n(grad, n, 0.0);
  return s_.cost == nullptr || std::isfinite(objective(x, grad));
}

bool TranscriptionNlp::eval_g(Index /*n*/, const Number* x, bool new_x, Index /*m*/, Number* g) {
  evaluateAt(x, new_x, false);
  const ObstacleModel& ob = *s_.obstacles;
  const double sc = s_.inv_obstacle_scale;
  const int n = s_.intervals;
  Eigen::Vector2d grad;
  for (int k = 0; k < n; ++k) {
    const IntervalEval& e = s_.model->interval(k);
    Eigen::Map<core::StateVector>(g + kX * k) = e.defect.cwiseProduct(s_.inv_scale);
    const Eigen::Vector3d p = core::position(e.xc);
    Number* gc = g + kX * n + kCollocationRows * k;
    gc[0] = ob.wall(p, &grad) * sc;
    gc[1] = (p.z() - ob.z_low_m) * sc;
    gc[2] = (ob.z_high_m - p.z()) * sc;
  }
  for (int k = 1; k <= n; ++k) {
    g[(kX + kCollocationRows) * n + k - 1] = ob.wall(s_.z[static_cast<std::size_t>(k)].head<3>(), &grad) * sc;
  }
  return std::all_of(g, g + s_.numConstraints(), [](Number a) { return std::isfinite(a); });
}

bool TranscriptionNlp::eval_jac_g(Index /*n*/, const Number* x, bool new_x, Index /*m*/, Index /*nele*/, Index* rows,
                                  Index* cols, Number* values) {
  if (values == nullptr) {
    structure(rows, cols);
    return true;
  }
  evaluateAt(x, new_x, true);
  const ObstacleModel& ob = *s_.obstacles;
  const double sc = s_.inv_obstacle_scale;
  const int n = s_.intervals;
  Number* v = values;
  Eigen::Vector2d grad;
  // Defect rows: w_i [∂d_i/∂z_k, ∂d_i/∂z_{k+1}, ∂d_i/∂h].
  for (int k = 0; k < n; ++k) {
    const IntervalEval& e = s_.model->interval(k);
    for (int i = 0; i < kX; ++i) {
      const double w = s_.inv_scale[i];
      for (int c = 0; c < kZ; ++c) *v++ = w * e.dd_dzk(i, c);
      for (int c = 0; c < kZ; ++c) *v++ = w * e.dd_dzk1(i, c);
      *v++ = w * e.dd_dh[i];
    }
  }
  // Collocation rows: ∂g/∂(x_c position) — wall (∇d, 0), floor (0, 0, 1), ceiling (0, 0, −1) —
  // times ∂x_c/∂(z_k, z_{k+1}, h).
  for (int k = 0; k < n; ++k) {
    const IntervalEval& e = s_.model->interval(k);
    (void)ob.wall(core::position(e.xc), &grad);
    Eigen::Matrix3d dg_dp;
    dg_dp << grad.x(), grad.y(), 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0;
    dg_dp *= sc;
    const Eigen::Matrix<double, 3, kZ> jk = dg_dp * e.dxc_dzk.topRows<3>();
    const Eigen::Matrix<double, 3, kZ> jk1 = dg_dp * e.dxc_dzk1.topRows<3>();
    const Eigen::Vector3d jh = dg_dp * core::position(e.dxc_dh);
    for (int r = 0; r < kCollocationRows; ++r) {
      for (int c = 0; c < kZ; ++c) *v++ = jk(r, c);
      for (int c = 0; c < kZ; ++c) *v++ = jk1(r, c);
      *v++ = jh[r];
    }
  }
  // Knot wall rows: ∇d at (x_k, y_k).
  for (int k = 1; k <= n; ++k) {
    (void)ob.wall(s_.z[static_cast<std::size_t>(k)].head<3>(), &grad);
    *v++ = sc * grad.x();
    *v++ = sc * grad.y();
  }
  return std::all_of(values, v, [](Number a) { return std::isfinite(a); });
}

void TranscriptionNlp::structure(Index* rows, Index* cols) const {
  const int n = s_.intervals;
  Index e = 0;
  const auto entry = [&](Index row, Index col) {
    rows[e] = row;
    cols[e] = col;
    ++e;
  };
  const auto intervalRow = [&](Index row, int k) {
    for (int c = 0; c < kZ; ++c) entry(row, var(k, c));
    for (int c = 0; c < kZ; ++c) entry(row, var(k + 1, c));
    entry(row, hVar());
  };
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < kX; ++i) intervalRow(kX * k + i, k);
  }
  for (int k = 0; k < n; ++k) {
    for (int r = 0; r < kCollocationRows; ++r) intervalRow(kX * n + kCollocationRows * k + r, k);
  }
  for (int k = 1; k <= n; ++k) {
    const Index row = (kX + kCollocationRows) * n + k - 1;
    entry(row, var(k, kPx));
    entry(row, var(k, kPx + 1));
  }
}

void TranscriptionNlp::finalize_solution(Ipopt::SolverReturn /*status*/, Index n, const Number* x, const Number* z_L,
                                         const Number* z_U, Index m, const Number* /*g*/, const Number* lambda,
                                         Number /*obj*/, const Ipopt::IpoptData* /*data*/,
                                         Ipopt::IpoptCalculatedQuantities* /*cq*/) {
  evaluated_ = Evaluated::kNone;
  if (x == nullptr) return;
  load(x);
  if (z_L == nullptr || z_U == nullptr || lambda == nullptr) return;
  s_.z_lower.assign(z_L, z_L + n);
  s_.z_upper.assign(z_U, z_U + n);
  s_.lambda.assign(lambda, lambda + m);
  s_.have_multipliers = true;
}

bool TranscriptionNlp::intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number /*obj*/,
                                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                                             Number /*regularization*/, Number /*alpha_du*/, Number /*alpha_pr*/,
                                             Index /*ls_trials*/, const Ipopt::IpoptData* data,
                                             Ipopt::IpoptCalculatedQuantities* cq) {
  // The current iterate in the TNLP's variables (fixed ones included), through the adapter
  // between Ipopt's NLP and this TNLP. In the restoration phase the algorithm's NLP is not
  // that adapter's: no iterate then.
  Ipopt::TNLPAdapter* adapter = nullptr;
  if (mode == Ipopt::RegularMode && data != nullptr && cq != nullptr) {
    auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(cq->GetIpoptNLP()));
    if (orig != nullptr) adapter = dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp()));
  }
  if (adapter != nullptr) {
    adapter->ResortX(*data->curr()->x(), x_iterate_.data());
    load(x_iterate_.data());
    evaluated_ = Evaluated::kNone;
  }
  return !s_.on_iterate || s_.on_iterate(static_cast<int>(iter), adapter != nullptr);
}

}  // namespace aerobat::planning::detail
