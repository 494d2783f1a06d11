#pragma once
/// \file stereo_camera_model.hpp
/// Camera poses and projections of the gimballed stereo rig as the filter models them.
///
/// The rig (model/camera_rig.hpp, thesis §3.2.2) sits on a roll/pitch gimbal: the cameras stay
/// LEVEL and look along the vehicle yaw, so the camera-to-body rotation is not constant. From
/// a body pose (R_BtoW, p_W) the filter takes the rig's left camera (model::StereoRig::
/// leftPoseOfBody, the same geometry the simulated cameras use):
///   R_CtoW = Rz(yaw(R_BtoW)) * R_level,  yaw = atan2(R(1,0), R(0,0))  (z-y-x Euler yaw),
///   p_CinW = p_W (left camera at the centre of mass),
/// and the right camera `baseline` along the left camera's x axis. R_level maps the camera
/// axes (x right, y down, z forward) to W at yaw 0. The roll and pitch of the body therefore
/// do not enter the measurements; the unscented Jacobians (msckf_updater.hpp) capture this
/// without any hand-derived gimbal Jacobian.

#include <Eigen/Core>

#include "aerobat/estimation/feature_frame.hpp"
#include "aerobat/model/camera_rig.hpp"

namespace aerobat::estimation {

/// Left camera pose in W (the rig's camera pose type).
using CameraPoseW = model::CameraPose;

class StereoCameraModel {
 public:
  StereoCameraModel() = default;
  explicit StereoCameraModel(const StereoIntrinsics& k) noexcept : k_(k) {}

  [[nodiscard]] const StereoIntrinsics& intrinsics() const noexcept { return k_; }

  /// Left camera pose of the gimballed rig for a body pose (file comment).
  [[nodiscard]] static CameraPoseW leftCamera(const Eigen::Matrix3d& R_BtoW, const Eigen::Vector3d& p_W) noexcept;

  /// Pixel coordinates [u_l, v_l, u_r, v_r] of p_W seen from the left camera pose `cam`.
  /// Returns false when the point is not in front of the cameras (depth <= min_depth_m).
  [[nodiscard]] bool project(const CameraPoseW& cam, const Eigen::Vector3d& p_W, Eigen::Vector4d& uv,
                             double min_depth_m = 1e-3) const noexcept;

  /// d[u_l, v_l, u_r, v_r] / d p_W at the point (thesis eq. 5.12, H_p = J [R_L^T; R_R^T]).
  [[nodiscard]] Eigen::Matrix<double, 4, 3> pointJacobian(const CameraPoseW& cam, const Eigen::Vector3d& p_W) const noexcept;

 private:
  StereoIntrinsics k_;
};

}  // namespace aerobat::estimation
