#include "aerobat/core/pose_extrapolation.hpp"

#include <algorithm>
#include <cmath>

#include "aerobat/core/rotation.hpp"

namespace aerobat::core {

PoseYaw extrapolatePose(const StateVector& x, double dt_s) {
  const Eigen::Vector3d euler = x.segment<3>(sx::kEuler);
  const Eigen::Vector3d v_B = x.segment<3>(sx::kVel);
  const Eigen::Vector3d omega_B = x.segment<3>(sx::kOmega);
  const Eigen::Matrix3d R_BtoW = eulerToRotation<double>(euler);
  const double c_theta = std::max(std::abs(std::cos(euler[1])), 1e-3);
  const double yaw_rate = (omega_B[1] * std::sin(euler[0]) + omega_B[2] * std::cos(euler[0])) / c_theta;
  PoseYaw pose;
  pose.p_BinW = x.segment<3>(sx::kPos) + dt_s * (R_BtoW * v_B);
  pose.yaw = euler[2] + dt_s * yaw_rate;
  return pose;
}

}  // namespace aerobat::core
