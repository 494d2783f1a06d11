#pragma once
/// \file filter_state.hpp
/// The data of S-UKF-LG (OpenVINS-style: data here, maths in state_helper.hpp, steps in
/// imu_propagator.hpp and msckf_updater.hpp).
///
/// Mean: the IMU state chi = (R_BtoW, v_W, p_W) in SE_2(3) plus the biases (b_g, b_a) in R^6
/// (thesis eq. 5.3), and a sliding window of camera clones, each the body pose
/// (R_BtoW, p_W) in SE(3) at a frame time (eq. 5.4). The camera pose follows from a clone
/// through the gimbal model (stereo_camera_model.hpp); the rig is known, so the camera-to-IMU
/// transform of eq. 5.4/5.6 is not estimated.
///
/// Error (thesis eq. 5.6), RIGHT-INVARIANT on the groups, retraction by left multiplication
/// as in eq. 5.14:
///   chi    = exp_SE2(3)([phi, nu, rho]) * chi_est      b = b_est + db
///   clone  = exp_SE(3)([phi_i, rho_i]) * clone_est
/// i.e. R = exp(phi) R_est, v = exp(phi) v_est + J_l(phi) nu, p = exp(phi) p_est + J_l(phi) rho.
/// Right-invariant because (Barrau & Bonnabel 2017) its IMU error dynamics are autonomous up to
/// the bias terms, the clone augmentation Jacobian is a pure selection, and the unobservable
/// directions of VIO (global position, yaw) do not depend on the estimate, which keeps the
/// filter consistent without observability constraints.
///
/// Covariance layout: [phi (3), nu (3), rho (3), db_g (3), db_a (3), clone_0 (6), clone_1 (6), ...],
/// clones oldest first, each [phi_i (3), rho_i (3)].

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/time.hpp"

namespace aerobat::estimation {

/// Offsets into the error state.
namespace err {
inline constexpr int kAtt = 0;   ///< phi: world-frame rotation error, rad
inline constexpr int kVel = 3;   ///< nu, m/s
inline constexpr int kPos = 6;   ///< rho, m
inline constexpr int kBg = 9;    ///< gyro bias error, rad/s
inline constexpr int kBa = 12;   ///< accel bias error, m/s^2
inline constexpr int kImuDim = 15;
inline constexpr int kCloneDim = 6;  ///< [phi_i, rho_i]
}  // namespace err

using Matrix15d = Eigen::Matrix<double, err::kImuDim, err::kImuDim>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// IMU state at t_ns.
struct ImuState {
  core::TimeNs t_ns = 0;
  Eigen::Matrix3d R_BtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg_B = Eigen::Vector3d::Zero();  ///< gyro bias, rad/s (gyro = omega + b_g + n)
  Eigen::Vector3d ba_B = Eigen::Vector3d::Zero();  ///< accel bias, m/s^2

  [[nodiscard]] bool allFinite() const noexcept {
    return R_BtoW.allFinite() && v_W.allFinite() && p_W.allFinite() && bg_B.allFinite() && ba_B.allFinite();
  }
};

/// Body pose at the time of one camera frame.
struct CameraClone {
  std::uint64_t id = 0;  ///< increasing per frame; feature observations refer to it
  core::TimeNs t_ns = 0;
  Eigen::Matrix3d R_BtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

/// Mean and covariance of the filter.
struct FilterState {
  ImuState imu;
  std::vector<CameraClone> clones;  ///< oldest first
  Eigen::MatrixXd P;                ///< kImuDim + kCloneDim * clones.size() square

  [[nodiscard]] int dim() const noexcept { return err::kImuDim + err::kCloneDim * static_cast<int>(clones.size()); }
  [[nodiscard]] static int cloneOffset(int index) noexcept { return err::kImuDim + err::kCloneDim * index; }
  /// Index of the clone with this id, or -1.
  [[nodiscard]] int cloneIndex(std::uint64_t id) const noexcept {
    for (std::size_t i = 0; i < clones.size(); ++i) {
      if (clones[i].id == id) return static_cast<int>(i);
    }
    return -1;
  }
};

}  // namespace aerobat::estimation
