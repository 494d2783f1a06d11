#include "aerobat/model/camera_rig.hpp"

#include <cmath>

namespace aerobat::model {

PinholeIntrinsics PinholeIntrinsics::fromGeometry(const CameraGeometry& geometry) noexcept {
  PinholeIntrinsics k;
  k.width = geometry.width;
  k.height = geometry.height;
  k.fx = 0.5 * geometry.width / std::tan(0.5 * geometry.hfov_rad);
  k.fy = k.fx;
  k.cx = 0.5 * (geometry.width - 1);
  k.cy = 0.5 * (geometry.height - 1);
  return k;
}

CameraPose StereoRig::leftPose(const Eigen::Vector3d& p_BinW, double yaw) noexcept {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  CameraPose pose;
  // Columns: camera x (right), y (down), z (forward) expressed in W.
  pose.R_CtoW << s, 0.0, c,  //
      -c, 0.0, s,            //
      0.0, -1.0, 0.0;
  pose.p_CinW = p_BinW;
  return pose;
}

CameraPose StereoRig::leftPoseOfBody(const Eigen::Matrix3d& R_BtoW, const Eigen::Vector3d& p_BinW) noexcept {
  return leftPose(p_BinW, std::atan2(R_BtoW(1, 0), R_BtoW(0, 0)));
}

CameraPose StereoRig::rightPose(const Eigen::Vector3d& p_BinW, double yaw) const noexcept {
  CameraPose pose = leftPose(p_BinW, yaw);
  pose.p_CinW += baseline_m_ * pose.R_CtoW.col(0);
  return pose;
}

std::optional<Eigen::Vector2d> StereoRig::project(const CameraPose& pose, const Eigen::Vector3d& p_W,
                                                  double min_depth_m) const noexcept {
  const Eigen::Vector3d p_C = pose.toCamera(p_W);
  if (!(p_C.z() >= min_depth_m)) return std::nullopt;
  const Eigen::Vector2d uv = intrinsics_.project(p_C);
  if (!intrinsics_.contains(uv)) return std::nullopt;
  return uv;
}

}  // namespace aerobat::model
