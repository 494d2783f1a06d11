#include "aerobat/estimation/stereo_camera_model.hpp"

#include <cmath>

namespace aerobat::estimation {

CameraPoseW StereoCameraModel::leftCamera(const Eigen::Matrix3d& R_BtoW, const Eigen::Vector3d& p_W) noexcept {
  const double yaw = std::atan2(R_BtoW(1, 0), R_BtoW(0, 0));
  const double c = std::cos(yaw), s = std::sin(yaw);
  CameraPoseW cam;
  // Columns: camera x (right), y (down), z (forward) in W; same as model::StereoRig::leftPose.
  cam.R_CtoW << s, 0.0, c,  //
      -c, 0.0, s,           //
      0.0, -1.0, 0.0;
  cam.p_CinW = p_W;
  return cam;
}

bool StereoCameraModel::project(const CameraPoseW& cam, const Eigen::Vector3d& p_W, Eigen::Vector4d& uv,
                                double min_depth_m) const noexcept {
  const Eigen::Vector3d p_L = cam.R_CtoW.transpose() * (p_W - cam.p_CinW);
  if (!(p_L.z() > min_depth_m)) return false;
  const double iz = 1.0 / p_L.z();
  uv[0] = k_.fx * p_L.x() * iz + k_.cx;
  uv[1] = k_.fy * p_L.y() * iz + k_.cy;
  uv[2] = k_.fx * (p_L.x() - k_.baseline_m) * iz + k_.cx;  // right camera: x shifted by the baseline
  uv[3] = uv[1];
  return true;
}

Eigen::Matrix<double, 4, 3> StereoCameraModel::pointJacobian(const CameraPoseW& cam,
                                                             const Eigen::Vector3d& p_W) const noexcept {
  const Eigen::Matrix3d R_WtoC = cam.R_CtoW.transpose();
  const Eigen::Vector3d p_L = R_WtoC * (p_W - cam.p_CinW);
  const double iz = 1.0 / p_L.z(), iz2 = iz * iz;
  const double x_r = p_L.x() - k_.baseline_m;
  Eigen::Matrix<double, 4, 3> J;
  J << k_.fx * iz, 0.0, -k_.fx * p_L.x() * iz2,  //
      0.0, k_.fy * iz, -k_.fy * p_L.y() * iz2,    //
      k_.fx * iz, 0.0, -k_.fx * x_r * iz2,        //
      0.0, k_.fy * iz, -k_.fy * p_L.y() * iz2;
  return J * R_WtoC;  // both cameras share the orientation of the rectified pair
}

}  // namespace aerobat::estimation
