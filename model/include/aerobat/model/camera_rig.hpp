#pragma once
/// \file camera_rig.hpp
/// Geometry of the stereo camera (thesis §3.2.2, §5.2.2): a rectified pinhole pair on a
/// roll/pitch gimbal, so the cameras stay level and look along the vehicle yaw. The left
/// camera sits at the vehicle position, the right one `baseline` to its right. Camera frame
/// C: x right, y down, z forward (core::StereoFrame). Pixel centres are at integer
/// coordinates: the image spans [-0.5, width - 0.5] x [-0.5, height - 0.5]. The one home of
/// the rig's poses: the simulated cameras (sim/) and the estimator's camera model use them.

#include <optional>

#include <Eigen/Core>

#include "aerobat/model/camera_geometry.hpp"

namespace aerobat::model {

/// Pinhole intrinsics without distortion (square pixels, centred principal point).
struct PinholeIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< pixels

  /// fx = (width / 2) / tan(hfov / 2), fy = fx, cx = (width - 1) / 2, cy = (height - 1) / 2.
  static PinholeIntrinsics fromGeometry(const CameraGeometry& geometry) noexcept;
  /// Pixel of a point in the camera frame (z > 0 expected).
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p_C) const noexcept {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  /// Is the pixel inside the image area?
  [[nodiscard]] bool contains(const Eigen::Vector2d& uv) const noexcept {
    return uv.x() >= -0.5 && uv.x() <= width - 0.5 && uv.y() >= -0.5 && uv.y() <= height - 0.5;
  }
};

/// Pose of one camera in W.
struct CameraPose {
  Eigen::Matrix3d R_CtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_CinW = Eigen::Vector3d::Zero();

  /// A point of W in this camera's frame.
  [[nodiscard]] Eigen::Vector3d toCamera(const Eigen::Vector3d& p_W) const noexcept {
    return R_CtoW.transpose() * (p_W - p_CinW);
  }
};

/// The gimballed stereo pair.
class StereoRig {
 public:
  explicit StereoRig(const CameraGeometry& geometry) noexcept
      : intrinsics_(PinholeIntrinsics::fromGeometry(geometry)), baseline_m_(geometry.baseline_m) {}

  [[nodiscard]] const PinholeIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  [[nodiscard]] double baseline() const noexcept { return baseline_m_; }
  /// Left camera at the vehicle position p_BinW, level, looking along `yaw` (rad).
  [[nodiscard]] static CameraPose leftPose(const Eigen::Vector3d& p_BinW, double yaw) noexcept;
  /// Left camera of a body pose: leftPose(p_BinW, yaw) with the z-y-x Euler yaw of R_BtoW,
  /// atan2(R(1, 0), R(0, 0)) (the estimator's path: its state holds a rotation, not angles).
  [[nodiscard]] static CameraPose leftPoseOfBody(const Eigen::Matrix3d& R_BtoW, const Eigen::Vector3d& p_BinW) noexcept;
  /// Right camera: the left pose moved `baseline` along the camera x axis (to the right).
  [[nodiscard]] CameraPose rightPose(const Eigen::Vector3d& p_BinW, double yaw) const noexcept;
  /// Pixel of p_W in the given camera, or nothing when behind it (z < min_depth_m) or
  /// outside the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const CameraPose& pose, const Eigen::Vector3d& p_W,
                                                       double min_depth_m = 0.05) const noexcept;
  /// Disparity (px) of a point at optical depth z_m: d = b f / z (thesis eq. 2.4).
  [[nodiscard]] double disparity(double z_m) const noexcept { return baseline_m_ * intrinsics_.fx / z_m; }

 private:
  PinholeIntrinsics intrinsics_;
  double baseline_m_;
};

}  // namespace aerobat::model
