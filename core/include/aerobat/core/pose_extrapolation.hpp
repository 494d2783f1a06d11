#pragma once
/// \file pose_extrapolation.hpp
/// A state moved forward by a short time at constant body velocity and yaw rate: how mapping
/// places a measurement taken a few sim steps after the newest estimate (≤ 50 ms), and how
/// map prediction extends the estimate past the tracked trajectory.

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::core {

/// Position and heading of the vehicle in W.
struct PoseYaw {
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  double yaw = 0.0;  ///< rad
};

/// `x` moved by `dt_s` (may be negative): p += dt R_BtoW v_B, yaw += dt ψ̇ with the z-y-x
/// Euler kinematics ψ̇ = (q sin φ + r cos φ) / cos θ (|cos θ| floored at 1e-3).
[[nodiscard]] PoseYaw extrapolatePose(const StateVector& x, double dt_s);

}  // namespace aerobat::core
