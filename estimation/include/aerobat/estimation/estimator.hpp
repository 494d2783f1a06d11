#pragma once
/// \file estimator.hpp
/// The estimator interface (agilib-style): feed IMU samples and camera frames in time order,
/// ask for the state at time t. Implementations: truth pass-through (in apps, it needs the
/// simulator), IMU dead reckoning (the thesis' baseline), S-UKF-LG (later).

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::estimation {

/// Navigation state: attitude, velocity, position and body rate; plus covariance diagonal.
struct NavState {
  core::TimeNs t_ns = 0;
  Eigen::Matrix3d R_BtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  /// Variances of [attitude (rad²), velocity (m²/s²), position (m²)]; zero when not tracked.
  Eigen::Matrix<double, 9, 1> cov_diag = Eigen::Matrix<double, 9, 1>::Zero();
};

/// Write a NavState into the r, euler, v_B, omega_B entries of a 16-state; the actuator entries
/// (deflections, thrust) are left as they are: the controller knows them from its commands.
void writeNavState(const NavState& nav, core::StateVector& x);
/// The NavState part of a 16-state.
[[nodiscard]] NavState navStateFrom(const core::StateVector& x, core::TimeNs t_ns);

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Start from a known state (the mission's initial state, as the thesis does).
  virtual void reset(const NavState& initial) = 0;
  /// Feed one IMU sample; samples arrive in time order.
  virtual void addImu(const core::ImuSample& sample) = 0;
  /// Current estimate (at the time of the last sample).
  [[nodiscard]] virtual NavState current() const = 0;
};

}  // namespace aerobat::estimation
