#include "aerobat/estimation/state_helper.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "aerobat/core/rotation.hpp"

namespace aerobat::estimation {
namespace {

/// Re-orthonormalise a rotation matrix that accumulated round-off.
Eigen::Matrix3d orthonormalised(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

/// T with [dtheta, dv, dp] = T [phi, nu, rho] (see navCovariance).
Matrix9d invariantToNav(const ImuState& imu) {
  Matrix9d T = Matrix9d::Identity();
  T.block<3, 3>(3, 0) = -core::skew<double>(imu.v_W);
  T.block<3, 3>(6, 0) = -core::skew<double>(imu.p_W);
  return T;
}

}  // namespace

void StateHelper::retractImu(ImuState& imu, const Eigen::Matrix<double, err::kImuDim, 1>& dx) {
  const core::ExtendedPose<double> eta = core::se23::exp<double>(dx.head<9>());
  const core::ExtendedPose<double> x{imu.R_BtoW, imu.v_W, imu.p_W};
  const core::ExtendedPose<double> y = eta * x;
  imu.R_BtoW = orthonormalised(y.R_BtoW);
  imu.v_W = y.v_W;
  imu.p_W = y.p_W;
  imu.bg_B += dx.segment<3>(err::kBg);
  imu.ba_B += dx.segment<3>(err::kBa);
}

CameraClone StateHelper::perturbed(const CameraClone& clone, const Vector6d& xi) {
  const Eigen::Vector3d phi = xi.head<3>();
  const Eigen::Matrix3d dR = core::so3::exp<double>(phi);
  CameraClone c = clone;
  c.R_BtoW = dR * clone.R_BtoW;
  c.p_W = dR * clone.p_W + core::so3::leftJacobian<double>(phi) * xi.tail<3>();
  return c;
}

void StateHelper::retract(FilterState& state, const Eigen::VectorXd& dx) {
  retractImu(state.imu, dx.head<err::kImuDim>());
  for (std::size_t i = 0; i < state.clones.size(); ++i) {
    CameraClone& c = state.clones[i];
    c = perturbed(c, dx.segment<err::kCloneDim>(FilterState::cloneOffset(static_cast<int>(i))));
    c.R_BtoW = orthonormalised(c.R_BtoW);
  }
}

void StateHelper::augmentClone(FilterState& state, std::uint64_t id) {
  const int n = state.dim();
  // J of eq. 5.11 selects [phi, rho] of the IMU error: rows kAtt..+3 and kPos..+3.
  Eigen::MatrixXd rows(err::kCloneDim, n);
  rows.topRows<3>() = state.P.middleRows<3>(err::kAtt);
  rows.bottomRows<3>() = state.P.middleRows<3>(err::kPos);
  Eigen::MatrixXd P(n + err::kCloneDim, n + err::kCloneDim);
  P.topLeftCorner(n, n) = state.P;
  P.bottomLeftCorner(err::kCloneDim, n) = rows;
  P.topRightCorner(n, err::kCloneDim) = rows.transpose();
  P.bottomRightCorner<3, 3>() = rows.block<3, 3>(3, err::kPos);
  P.block<3, 3>(n, n) = rows.block<3, 3>(0, err::kAtt);
  P.block<3, 3>(n, n + 3) = rows.block<3, 3>(0, err::kPos);
  P.block<3, 3>(n + 3, n) = rows.block<3, 3>(3, err::kAtt);
  state.P = std::move(P);

  CameraClone c;
  c.id = id;
  c.t_ns = state.imu.t_ns;
  c.R_BtoW = state.imu.R_BtoW;
  c.p_W = state.imu.p_W;
  state.clones.push_back(c);
}

void StateHelper::removeClone(FilterState& state, int index) {
  const int n = state.dim();
  const int off = FilterState::cloneOffset(index);
  const int tail = n - off - err::kCloneDim;
  Eigen::MatrixXd P(n - err::kCloneDim, n - err::kCloneDim);
  P.topLeftCorner(off, off) = state.P.topLeftCorner(off, off);
  P.topRightCorner(off, tail) = state.P.topRightCorner(off, tail);
  P.bottomLeftCorner(tail, off) = state.P.bottomLeftCorner(tail, off);
  P.bottomRightCorner(tail, tail) = state.P.bottomRightCorner(tail, tail);
  state.P = std::move(P);
  state.clones.erase(state.clones.begin() + index);
}

Matrix9d StateHelper::navCovariance(const ImuState& imu, const Eigen::Ref<const Eigen::MatrixXd>& P_imu) {
  const Matrix9d T = invariantToNav(imu);
  const Matrix9d P9 = P_imu.topLeftCorner<9, 9>();
  return T * P9 * T.transpose();
}

Matrix9d StateHelper::invariantCovariance(const ImuState& imu, const Matrix9d& P_nav) {
  Matrix9d T_inv = Matrix9d::Identity();  // inverse of invariantToNav: flip the off-diagonal signs
  T_inv.block<3, 3>(3, 0) = core::skew<double>(imu.v_W);
  T_inv.block<3, 3>(6, 0) = core::skew<double>(imu.p_W);
  return T_inv * P_nav * T_inv.transpose();
}

FilterState StateHelper::initialState(const NavState& nav, const Eigen::Vector3d& default_sigmas,
                                      double gyro_bias_sigma, double accel_bias_sigma) {
  FilterState s;
  s.imu.t_ns = nav.t_ns;
  s.imu.R_BtoW = orthonormalised(nav.R_BtoW);
  s.imu.v_W = nav.v_W;
  s.imu.p_W = nav.p_W;
  Matrix9d P_nav = Matrix9d::Zero();
  for (int i = 0; i < 9; ++i) {
    const double sigma = default_sigmas[i / 3];
    P_nav(i, i) = nav.cov_diag[i] > 0.0 ? nav.cov_diag[i] : sigma * sigma;
  }
  s.P = Eigen::MatrixXd::Zero(err::kImuDim, err::kImuDim);
  s.P.topLeftCorner<9, 9>() = invariantCovariance(s.imu, P_nav);
  s.P.block<3, 3>(err::kBg, err::kBg).diagonal().setConstant(gyro_bias_sigma * gyro_bias_sigma);
  s.P.block<3, 3>(err::kBa, err::kBa).diagonal().setConstant(accel_bias_sigma * accel_bias_sigma);
  return s;
}

DivergenceReason StateHelper::checkImu(const ImuState& imu, const Matrix15d& P, double max_position_sigma_m) {
  if (!imu.allFinite() || !P.allFinite()) return DivergenceReason::kNonFiniteState;
  const double scale = std::max(P.diagonal().maxCoeff(), 1e-300);
  if (P.diagonal().minCoeff() < -1e-9 * scale) return DivergenceReason::kCovarianceNotPositive;
  const Matrix9d P_nav = navCovariance(imu, P);
  if (P_nav.diagonal().segment<3>(6).maxCoeff() > max_position_sigma_m * max_position_sigma_m) {
    return DivergenceReason::kCovarianceExploded;
  }
  return DivergenceReason::kNone;
}

DivergenceReason StateHelper::check(const FilterState& state, double max_position_sigma_m) {
  if (!state.imu.allFinite() || !state.P.allFinite()) return DivergenceReason::kNonFiniteState;
  for (const CameraClone& c : state.clones) {
    if (!c.R_BtoW.allFinite() || !c.p_W.allFinite()) return DivergenceReason::kNonFiniteState;
  }
  const Eigen::VectorXd d = state.P.diagonal();
  if (d.minCoeff() <= 0.0) return DivergenceReason::kCovarianceNotPositive;
  // PSD test on the correlation matrix C, so that entries of very different scales (biases,
  // positions) get the same relative tolerance: C + eps I must admit a Cholesky factor. P is
  // singular right after an augmentation (the new clone equals the current pose), hence the eps.
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd C = s.asDiagonal() * state.P * s.asDiagonal();
  C.diagonal().array() += 1e-9;
  if (Eigen::LLT<Eigen::MatrixXd>(C).info() != Eigen::Success) return DivergenceReason::kCovarianceNotPositive;
  const Matrix9d P_nav = navCovariance(state.imu, state.P.topLeftCorner<err::kImuDim, err::kImuDim>());
  if (P_nav.diagonal().segment<3>(6).maxCoeff() > max_position_sigma_m * max_position_sigma_m) {
    return DivergenceReason::kCovarianceExploded;
  }
  return DivergenceReason::kNone;
}

}  // namespace aerobat::estimation
