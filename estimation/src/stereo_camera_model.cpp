#include "aerobat/estimation/stereo_camera_model.hpp"

namespace aerobat::estimation {

CameraPoseW StereoCameraModel::leftCamera(const Eigen::Matrix3d& R_BtoW, const Eigen::Vector3d& p_W) noexcept {
  return model::StereoRig::leftPoseOfBody(R_BtoW, p_W);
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
