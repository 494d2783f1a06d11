#pragma once
/// \file state_helper.hpp
/// The maths on FilterState (OpenVINS' StateHelper): retraction of an error onto the groups
/// (thesis eq. 5.14), clone augmentation (eq. 5.11) and marginalisation, conversion between the
/// right-invariant error and the plain world-frame errors reported in NavState, and health checks.

#include <Eigen/Core>

#include "aerobat/estimation/estimator.hpp"
#include "aerobat/estimation/filter_state.hpp"

namespace aerobat::estimation {

class StateHelper {
 public:
  /// Apply an error-state correction dx (size state.dim()) by left multiplication on
  /// SE_2(3) / SE(3) and addition on the biases (thesis eq. 5.14: chi <- exp(dx) chi).
  static void retract(FilterState& state, const Eigen::VectorXd& dx);
  /// The IMU part of retract() (dx = the 15 IMU entries).
  static void retractImu(ImuState& imu, const Eigen::Matrix<double, err::kImuDim, 1>& dx);
  /// A clone moved by a 6-dof right-invariant error [phi, rho]: exp_SE(3)(xi) * clone.
  [[nodiscard]] static CameraClone perturbed(const CameraClone& clone, const Vector6d& xi);

  /// Append a clone of the current body pose (thesis eq. 5.11). With the right-invariant error
  /// the clone error is exactly [phi, rho] of the IMU error, so J is a selection matrix and the
  /// new covariance rows/columns are copies of the pose rows/columns.
  static void augmentClone(FilterState& state, std::uint64_t id);
  /// Drop clone `index` (marginalising a Gaussian = deleting its rows and columns).
  static void removeClone(FilterState& state, int index);

  /// Covariance of the world-frame errors [dtheta, dv, dp] (R = exp(dtheta) R_est, v - v_est,
  /// p - p_est) from the invariant covariance of [phi, nu, rho]: first order, dtheta = phi,
  /// dv = nu - [v]x phi, dp = rho - [p]x phi.
  [[nodiscard]] static Matrix9d navCovariance(const ImuState& imu, const Eigen::Ref<const Eigen::MatrixXd>& P_imu);
  /// Inverse of navCovariance: invariant covariance from a world-frame one.
  [[nodiscard]] static Matrix9d invariantCovariance(const ImuState& imu, const Matrix9d& P_nav);

  /// Initial filter state at `nav` with covariance from its cov_diag (world-frame variances;
  /// entries <= 0 take `default_sigmas` = [attitude, velocity, position]) and the bias sigmas.
  [[nodiscard]] static FilterState initialState(const NavState& nav, const Eigen::Vector3d& default_sigmas,
                                                double gyro_bias_sigma, double accel_bias_sigma);

  /// kNone when the state is usable; otherwise why not. Checks finiteness of the mean and P,
  /// positive semi-definiteness of P (LDLT pivots, relative tolerance) and the position sigma.
  [[nodiscard]] static DivergenceReason check(const FilterState& state, double max_position_sigma_m);
  /// Cheap check of an IMU state with its 15x15 covariance (finite, position sigma, diagonal >= 0).
  [[nodiscard]] static DivergenceReason checkImu(const ImuState& imu, const Matrix15d& P, double max_position_sigma_m);
};

}  // namespace aerobat::estimation
