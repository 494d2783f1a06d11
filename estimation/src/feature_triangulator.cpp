#include "aerobat/estimation/feature_triangulator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace aerobat::estimation {
namespace {

/// Observation i relative to the anchor: h(theta) = R_iA [alpha, beta, 1] + rho t_i is the point
/// in camera i scaled by rho (projection is scale-free).
struct RelativePose {
  Eigen::Matrix3d R_iA;
  Eigen::Vector3d t_i;
};

/// Residuals (measured - predicted, px) and their Jacobian w.r.t. theta; false when a depth <= 0.
bool evaluate(const Eigen::Vector3d& theta, const std::vector<FeatureObservation>& obs,
              const std::vector<RelativePose>& rel, const StereoIntrinsics& k, Eigen::VectorXd& r, Eigen::MatrixXd& J) {
  const Eigen::Vector3d m(theta.x(), theta.y(), 1.0);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Eigen::Vector3d hl = rel[i].R_iA * m + theta.z() * rel[i].t_i;
    if (!(hl.z() > 1e-9)) return false;
    const Eigen::Vector3d hr = hl - Eigen::Vector3d(theta.z() * k.baseline_m, 0.0, 0.0);
    Eigen::Matrix3d dh;  // dh/dtheta, left camera
    dh.col(0) = rel[i].R_iA.col(0);
    dh.col(1) = rel[i].R_iA.col(1);
    dh.col(2) = rel[i].t_i;
    const Eigen::Vector2d uv_meas[2] = {obs[i].uv_left, obs[i].uv_right};
    const Eigen::Vector3d* hs[2] = {&hl, &hr};
    for (int c = 0; c < 2; ++c) {
      const Eigen::Vector3d& h = *hs[c];
      const double iz = 1.0 / h.z();
      Eigen::Matrix<double, 2, 3> dp;
      dp << k.fx * iz, 0.0, -k.fx * h.x() * iz * iz, 0.0, k.fy * iz, -k.fy * h.y() * iz * iz;
      Eigen::Matrix3d dhc = dh;
      if (c == 1) dhc(0, 2) -= k.baseline_m;
      const int row = static_cast<int>(4 * i) + 2 * c;
      r[row] = uv_meas[c].x() - (k.fx * h.x() * iz + k.cx);
      r[row + 1] = uv_meas[c].y() - (k.fy * h.y() * iz + k.cy);
      J.middleRows<2>(row) = dp * dhc;
    }
  }
  return true;
}

}  // namespace

std::optional<Triangulation> triangulate(const std::vector<FeatureObservation>& observations,
                                         const std::vector<CameraPoseW>& cams, const StereoCameraModel& model,
                                         const TriangulationOptions& options) {
  const std::size_t n = observations.size();
  if (n == 0 || cams.size() != n) return std::nullopt;
  const StereoIntrinsics& k = model.intrinsics();
  const CameraPoseW& anchor = cams.back();
  std::vector<RelativePose> rel(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d R_WtoCi = cams[i].R_CtoW.transpose();
    rel[i].R_iA = R_WtoCi * anchor.R_CtoW;
    rel[i].t_i = R_WtoCi * (anchor.p_CinW - cams[i].p_CinW);
  }

  // Start: the anchor's own stereo pair.
  const FeatureObservation& a = observations.back();
  const double disparity = a.uv_left.x() - a.uv_right.x();
  double rho = disparity > 0.0 ? disparity / (k.fx * k.baseline_m) : 1.0 / options.max_depth_m;
  rho = std::clamp(rho, 1.0 / options.max_depth_m, 1.0 / options.min_depth_m);
  Eigen::Vector3d theta((a.uv_left.x() - k.cx) / k.fx, (a.uv_left.y() - k.cy) / k.fy, rho);

  const int rows = static_cast<int>(4 * n);
  Eigen::VectorXd r(rows), r_try(rows);
  Eigen::MatrixXd J(rows, 3), J_try(rows, 3);
  if (!evaluate(theta, observations, rel, k, r, J)) return std::nullopt;
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Matrix3d JtJ = J.transpose() * J;
    const Eigen::Vector3d Jtr = J.transpose() * r;
    Eigen::Matrix3d A = JtJ;
    A.diagonal() *= 1.0 + lambda;
    const Eigen::Vector3d step = A.ldlt().solve(Jtr);
    if (!step.allFinite()) return std::nullopt;
    const Eigen::Vector3d theta_try = theta + step;
    if (theta_try.z() > 0.0 && evaluate(theta_try, observations, rel, k, r_try, J_try) &&
        r_try.squaredNorm() < cost) {
      theta = theta_try;
      r.swap(r_try);
      J.swap(J_try);
      const double new_cost = r.squaredNorm();
      const bool converged = cost - new_cost < 1e-10 * (1.0 + cost) || step.norm() < 1e-9;
      cost = new_cost;
      lambda = std::max(lambda * 0.1, 1e-9);
      if (converged) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) break;
    }
  }

  if (!(theta.z() > 0.0)) return std::nullopt;
  const Eigen::Vector3d m(theta.x(), theta.y(), 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double depth = (rel[i].R_iA * m + theta.z() * rel[i].t_i).z() / theta.z();
    if (!(depth >= options.min_depth_m && depth <= options.max_depth_m)) return std::nullopt;
  }
  Triangulation t;
  t.rms_px = std::sqrt(cost / rows);
  if (!(t.rms_px <= options.max_rms_px)) return std::nullopt;
  t.p_W = anchor.R_CtoW * m / theta.z() + anchor.p_CinW;
  return t;
}

}  // namespace aerobat::estimation
