#pragma once
/// \file vehicle_state.hpp
/// The 16-entry state and 4-entry input of DESIGN.md §3 / thesis §5.2.2:
///   x = [r_W (3), euler (3), delta = [d_a, d_e, d_r] (3), delta_t (1), v_B (3), omega_B (3)]
///   u = [omega_a, omega_e, omega_r (surface rates, rad/s), u_t (throttle, [0, 1])]
/// The left aileron deflects opposite to the right one (delta_al = -delta_ar = -d_a).

#include <Eigen/Core>

namespace aerobat::core {

inline constexpr int kStateDim = 16;
inline constexpr int kInputDim = 4;

/// Offsets into the state vector; for templated code working on raw Eigen vectors.
namespace sx {
inline constexpr int kPos = 0;       ///< r_W, m
inline constexpr int kEuler = 3;     ///< phi, theta, psi (z-y-x), rad
inline constexpr int kDefl = 6;      ///< delta_a, delta_e, delta_r, rad
inline constexpr int kThrust = 9;    ///< delta_t, N
inline constexpr int kVel = 10;      ///< v_B, m/s
inline constexpr int kOmega = 13;    ///< omega_B, rad/s
}  // namespace sx

/// Offsets into the input vector.
namespace su {
inline constexpr int kSurfaceRates = 0;  ///< omega_a, omega_e, omega_r, rad/s
inline constexpr int kThrottle = 3;      ///< u_t in [0, 1]
}  // namespace su

template <typename T>
using StateVec = Eigen::Matrix<T, kStateDim, 1>;
template <typename T>
using InputVec = Eigen::Matrix<T, kInputDim, 1>;
using StateVector = StateVec<double>;
using InputVector = InputVec<double>;

/// Vehicle state with named views onto one contiguous 16-vector.
struct VehicleState {
  StateVector x = StateVector::Zero();

  auto p_W() { return x.segment<3>(sx::kPos); }
  auto p_W() const { return x.segment<3>(sx::kPos); }
  auto euler() { return x.segment<3>(sx::kEuler); }
  auto euler() const { return x.segment<3>(sx::kEuler); }
  auto deflections() { return x.segment<3>(sx::kDefl); }
  auto deflections() const { return x.segment<3>(sx::kDefl); }
  double& thrust() { return x[sx::kThrust]; }
  double thrust() const { return x[sx::kThrust]; }
  auto v_B() { return x.segment<3>(sx::kVel); }
  auto v_B() const { return x.segment<3>(sx::kVel); }
  auto omega_B() { return x.segment<3>(sx::kOmega); }
  auto omega_B() const { return x.segment<3>(sx::kOmega); }
};

/// Control input with named views onto one contiguous 4-vector.
struct ControlInput {
  InputVector u = InputVector::Zero();

  auto surfaceRates() { return u.segment<3>(su::kSurfaceRates); }
  auto surfaceRates() const { return u.segment<3>(su::kSurfaceRates); }
  double& throttle() { return u[su::kThrottle]; }
  double throttle() const { return u[su::kThrottle]; }
};

}  // namespace aerobat::core
