#include "aerobat/estimation/msckf_updater.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include "aerobat/estimation/state_helper.hpp"

namespace aerobat::estimation {
namespace {
constexpr int kN = err::kCloneDim;  // sigma-point dimension of one clone block
}

MsckfUpdater::MsckfUpdater(const UpdaterOptions& options, int max_clones)
    : options_(options), chi2_(options.chi2_confidence, 4 * max_clones) {
  triangulation_.min_depth_m = options.min_depth_m;
  triangulation_.max_depth_m = options.max_depth_m;
  triangulation_.max_rms_px = options.max_triangulation_rms_px;
  // Scaled unscented transform (thesis eq. 2.3 with kappa -> lambda = alpha^2 (n + kappa) - n).
  const double n_plus_lambda = options.ukf_alpha * options.ukf_alpha * (kN + options.ukf_kappa);
  spread_ = std::sqrt(n_plus_lambda);
}

const Eigen::Matrix<double, 6, 6>* MsckfUpdater::cloneFactor(const FilterState& state, int index) {
  const auto i = static_cast<std::size_t>(index);
  if (factor_state_[i] == 0) {
    const int off = FilterState::cloneOffset(index);
    Eigen::Matrix<double, 6, 6> P = state.P.block<kN, kN>(off, off);
    P = 0.5 * (P + P.transpose());
    Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(P);
    if (llt.info() != Eigen::Success) {  // tiny negative pivots from round-off: add a jitter
      P.diagonal().array() += 1e-12 * (1.0 + P.diagonal().maxCoeff());
      llt.compute(P);
    }
    factor_state_[i] = llt.info() == Eigen::Success ? 1 : 2;
    if (factor_state_[i] == 1) factors_[i] = llt.matrixL();
  }
  return factor_state_[i] == 1 ? &factors_[i] : nullptr;
}

bool MsckfUpdater::linearizeObservation(const CameraClone& clone, const Eigen::Matrix<double, 6, 6>& P_clone,
                                        const Eigen::Vector3d& p_f, const StereoCameraModel& model,
                                        Eigen::Vector4d& y_mean, Eigen::Matrix<double, 4, 6>& H) const {
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(P_clone);
  if (llt.info() != Eigen::Success) return false;
  return unscented(clone, llt.matrixL(), p_f, model, y_mean, H);
}

bool MsckfUpdater::unscented(const CameraClone& c, const Eigen::Matrix<double, 6, 6>& L, const Eigen::Vector3d& p_f,
                             const StereoCameraModel& model, Eigen::Vector4d& y_mean,
                             Eigen::Matrix<double, 4, 6>& H) const {
  const double min_depth = 0.5 * options_.min_depth_m;
  Eigen::Vector4d y0, yp, ym;
  if (!model.project(StereoCameraModel::leftCamera(c.R_BtoW, c.p_W), p_f, y0, min_depth)) return false;
  Eigen::Matrix<double, 4, 6> D;
  for (int k = 0; k < kN; ++k) {
    const Vector6d xi = spread_ * L.col(k);
    const CameraClone cp = StateHelper::perturbed(c, xi);
    const CameraClone cm = StateHelper::perturbed(c, -xi);
    if (!model.project(StereoCameraModel::leftCamera(cp.R_BtoW, cp.p_W), p_f, yp, min_depth) ||
        !model.project(StereoCameraModel::leftCamera(cm.R_BtoW, cm.p_W), p_f, ym, min_depth)) {
      return false;
    }
    D.col(k) = yp - ym;
  }
  // Prediction at the mean, not the weighted sigma-point mean: the latter's second-order term
  // (1/2 tr(Hess h P), independent of alpha) averages the projection over the clone's absolute
  // uncertainty with the feature held fixed, although the feature -- triangulated from the same
  // clones -- shares that uncertainty. The Monte-Carlo NEES is closer to 3 this way.
  y_mean = y0;
  // H = P_xy^T P^-1 = D L^-1 / (2c):  L^T H^T = D^T / (2c).
  H = L.transpose().triangularView<Eigen::Upper>().solve(D.transpose() / (2.0 * spread_)).transpose();
  return true;
}

MsckfUpdater::Outcome MsckfUpdater::linearise(const FilterState& state, const FeatureTrack& track,
                                              const StereoCameraModel& model, Residual& out) {
  std::vector<FeatureObservation> obs;
  std::vector<CameraPoseW> cams;
  out.clones.clear();
  for (const FeatureObservation& o : track.observations) {
    const int idx = state.cloneIndex(o.clone_id);
    if (idx < 0) continue;
    obs.push_back(o);
    const CameraClone& c = state.clones[static_cast<std::size_t>(idx)];
    cams.push_back(StereoCameraModel::leftCamera(c.R_BtoW, c.p_W));
    out.clones.push_back(idx);
  }
  const int m = static_cast<int>(obs.size());
  if (m < options_.min_track_length) return Outcome::kTooShort;
  const std::optional<Triangulation> tri = triangulate(obs, cams, model, triangulation_);
  if (!tri) return Outcome::kTriangulation;

  const int rows = 4 * m;
  out.H.resize(static_cast<std::size_t>(m));
  out.r.resize(rows);
  Eigen::MatrixXd Hf(rows, 3);
  for (int i = 0; i < m; ++i) {
    Eigen::Vector4d y_ukf;
    const int idx = out.clones[static_cast<std::size_t>(i)];
    const Eigen::Matrix<double, 6, 6>* L = cloneFactor(state, idx);
    if (L == nullptr ||
        !unscented(state.clones[static_cast<std::size_t>(idx)], *L, tri->p_W, model, y_ukf, out.H[static_cast<std::size_t>(i)])) {
      return Outcome::kProjection;
    }
    const FeatureObservation& o = obs[static_cast<std::size_t>(i)];
    out.r.segment<4>(4 * i) = Eigen::Vector4d(o.uv_left.x(), o.uv_left.y(), o.uv_right.x(), o.uv_right.y()) - y_ukf;
    Hf.middleRows<4>(4 * i) = model.pointJacobian(cams[static_cast<std::size_t>(i)], tri->p_W);
  }
  // Null-space projection (eq. 5.13), implicitly: with Q_f an orthonormal basis of range(H_f)
  // and A one of its complement, A A^T = I - Q_f Q_f^T, so everything the update needs follows
  // from the 4m x 3 matrix Q_f instead of the (4m - 3) x 6m projected Jacobian.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Hf);
  out.Qf = qr.householderQ() * Eigen::MatrixXd::Identity(rows, 3);
  out.dof = rows - 3;

  if (!gate(state, Hf, out)) return Outcome::kGated;
  return Outcome::kOk;
}

bool MsckfUpdater::gate(const FilterState& state, const Eigen::MatrixXd& Hf, Residual& res) const {
  // chi^2 gate on r_o^T (A^T C A)^-1 r_o with C = H_x P H_x^T + sigma^2 I, computed as
  // r^T (C^-1 - C^-1 H_f (H_f^T C^-1 H_f)^-1 H_f^T C^-1) r (the same number, 4m x 4m algebra
  // with block-diagonal H_x).
  const int m = static_cast<int>(res.clones.size()), rows = 4 * m;
  Eigen::MatrixXd C(rows, rows);
  for (int i = 0; i < m; ++i) {
    const int oi = FilterState::cloneOffset(res.clones[static_cast<std::size_t>(i)]);
    const Eigen::Matrix<double, 4, 6>& Hi = res.H[static_cast<std::size_t>(i)];
    for (int j = 0; j <= i; ++j) {
      const int oj = FilterState::cloneOffset(res.clones[static_cast<std::size_t>(j)]);
      const Eigen::Matrix4d Cij = Hi * state.P.block<kN, kN>(oi, oj) * res.H[static_cast<std::size_t>(j)].transpose();
      C.block<4, 4>(4 * i, 4 * j) = Cij;
      C.block<4, 4>(4 * j, 4 * i) = Cij.transpose();
    }
  }
  C.diagonal().array() += options_.feature_noise_px * options_.feature_noise_px;
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::VectorXd Ci_r = llt.solve(res.r);
  const Eigen::MatrixXd Ci_Hf = llt.solve(Hf);
  const Eigen::Vector3d Hf_Ci_r = Hf.transpose() * Ci_r;
  const Eigen::Matrix3d Hf_Ci_Hf = Hf.transpose() * Ci_Hf;
  res.nis = res.r.dot(Ci_r) - Hf_Ci_r.dot(Hf_Ci_Hf.ldlt().solve(Hf_Ci_r));
  return res.nis <= chi2_(res.dof);
}

UpdateStats MsckfUpdater::update(FilterState& state, const std::vector<FeatureTrack>& tracks,
                                 const StereoCameraModel& model, std::vector<std::int64_t>& used_ids) {
  UpdateStats stats;
  stats.candidates = static_cast<int>(tracks.size());
  if (tracks.empty() || state.clones.empty()) return stats;
  factors_.assign(state.clones.size(), Eigen::Matrix<double, 6, 6>::Zero());
  factor_state_.assign(state.clones.size(), 0);

  const int n = state.dim();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);  // sum of H^T H
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);     // sum of H^T r
  Residual res;
  for (const FeatureTrack& track : tracks) {
    switch (linearise(state, track, model, res)) {
      case Outcome::kTooShort: ++stats.too_short; continue;
      case Outcome::kTriangulation: ++stats.triangulation_failed; continue;
      case Outcome::kProjection: ++stats.projection_failed; continue;
      case Outcome::kGated: ++stats.gated; continue;
      case Outcome::kOk: break;
    }
    accumulate(res, M, b);
    ++stats.used;
    stats.residual_rows += res.dof;
    stats.nis_sum += res.nis;
    stats.nis_dof += res.dof;
    used_ids.push_back(track.id);
  }
  if (stats.used == 0) return stats;

  applyUpdate(state, M, b);
  return stats;
}

void MsckfUpdater::accumulate(const Residual& res, Eigen::MatrixXd& M, Eigen::VectorXd& b) {
  // H_o^T H_o = H_x^T H_x - G^T G and H_o^T r_o = H_x^T (r - Q_f Q_f^T r), G = Q_f^T H_x:
  // block-diagonal plus rank 3.
  const int m = static_cast<int>(res.clones.size());
  const Eigen::VectorXd r_perp = res.r - res.Qf * (res.Qf.transpose() * res.r);
  Eigen::MatrixXd G(3, kN * m);
  for (int a = 0; a < m; ++a) {
    G.middleCols<kN>(kN * a) = res.Qf.middleRows<4>(4 * a).transpose() * res.H[static_cast<std::size_t>(a)];
  }
  for (int a = 0; a < m; ++a) {
    const Eigen::Matrix<double, 4, 6>& Ha = res.H[static_cast<std::size_t>(a)];
    const int oa = FilterState::cloneOffset(res.clones[static_cast<std::size_t>(a)]);
    b.segment<kN>(oa) += Ha.transpose() * r_perp.segment<4>(4 * a);
    M.block<kN, kN>(oa, oa) += Ha.transpose() * Ha;
    for (int c = 0; c < m; ++c) {
      const int oc = FilterState::cloneOffset(res.clones[static_cast<std::size_t>(c)]);
      M.block<kN, kN>(oa, oc) -= G.middleCols<kN>(kN * a).transpose() * G.middleCols<kN>(kN * c);
    }
  }
}

void MsckfUpdater::applyUpdate(FilterState& state, const Eigen::MatrixXd& M, const Eigen::VectorXd& b) const {
  const int n = state.dim();
  // Stacked Kalman update in n x n form (file comment of the header): Z = (P M + s2 I)^-1 P.
  // M is zero outside the clone block, so P M + s2 I is block upper-triangular,
  //   [s2 I  P_IC M_CC; 0  s2 I + P_CC M_CC],
  // and only its clone block needs a factorisation.
  const double s2 = options_.feature_noise_px * options_.feature_noise_px;
  constexpr int kI = err::kImuDim;
  const int nc = n - kI;
  const Eigen::MatrixXd M_cc = M.bottomRightCorner(nc, nc);
  Eigen::MatrixXd A_cc = state.P.bottomRightCorner(nc, nc) * M_cc;
  A_cc.diagonal().array() += s2;
  Eigen::MatrixXd Z(n, n);
  Z.bottomRows(nc) = Eigen::PartialPivLU<Eigen::MatrixXd>(A_cc).solve(state.P.bottomRows(nc));
  Z.topRows(kI) = (state.P.topRows(kI) - (state.P.topRightCorner(kI, nc) * M_cc) * Z.bottomRows(nc)) / s2;
  const Eigen::VectorXd dx = Z.bottomRows(nc).transpose() * b.tail(nc);
  const Eigen::MatrixXd P_new = s2 * Z.transpose();
  state.P = 0.5 * (P_new + P_new.transpose());
  StateHelper::retract(state, dx);
}

}  // namespace aerobat::estimation
