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

/// Named views of a state or input vector, for any scalar (double, ceres::Jet): each returns
/// the Eigen segment of one quantity (or a reference to the entry), writable on a non-const
/// vector. Use them instead of raw index expressions; sx:: / su:: remain for code that needs
/// the index itself (Jacobian blocks, bounds tables of the transcription's knot vectors). A
/// temporary vector is refused: its view would dangle.

/// r_W, m.
template <typename T>
auto position(StateVec<T>& x) { return x.template segment<3>(sx::kPos); }
template <typename T>
auto position(const StateVec<T>& x) { return x.template segment<3>(sx::kPos); }
template <typename T>
void position(const StateVec<T>&&) = delete;

/// [roll, pitch, yaw] (z-y-x), rad.
template <typename T>
auto euler(StateVec<T>& x) { return x.template segment<3>(sx::kEuler); }
template <typename T>
auto euler(const StateVec<T>& x) { return x.template segment<3>(sx::kEuler); }
template <typename T>
void euler(const StateVec<T>&&) = delete;

/// roll, rad.
template <typename T>
T& roll(StateVec<T>& x) { return x[sx::kEuler]; }
template <typename T>
const T& roll(const StateVec<T>& x) { return x[sx::kEuler]; }
template <typename T>
void roll(const StateVec<T>&&) = delete;

/// pitch, rad (positive nose down with z up).
template <typename T>
T& pitch(StateVec<T>& x) { return x[sx::kEuler + 1]; }
template <typename T>
const T& pitch(const StateVec<T>& x) { return x[sx::kEuler + 1]; }
template <typename T>
void pitch(const StateVec<T>&&) = delete;

/// yaw (heading), rad.
template <typename T>
T& yaw(StateVec<T>& x) { return x[sx::kEuler + 2]; }
template <typename T>
const T& yaw(const StateVec<T>& x) { return x[sx::kEuler + 2]; }
template <typename T>
void yaw(const StateVec<T>&&) = delete;

/// delta = [d_a, d_e, d_r], rad.
template <typename T>
auto deflections(StateVec<T>& x) { return x.template segment<3>(sx::kDefl); }
template <typename T>
auto deflections(const StateVec<T>& x) { return x.template segment<3>(sx::kDefl); }
template <typename T>
void deflections(const StateVec<T>&&) = delete;

/// delta_t, N.
template <typename T>
T& thrust(StateVec<T>& x) { return x[sx::kThrust]; }
template <typename T>
const T& thrust(const StateVec<T>& x) { return x[sx::kThrust]; }
template <typename T>
void thrust(const StateVec<T>&&) = delete;

/// v_B: the velocity in the body frame, m/s.
template <typename T>
auto velocity(StateVec<T>& x) { return x.template segment<3>(sx::kVel); }
template <typename T>
auto velocity(const StateVec<T>& x) { return x.template segment<3>(sx::kVel); }
template <typename T>
void velocity(const StateVec<T>&&) = delete;

/// omega_B: the angular velocity in the body frame, rad/s.
template <typename T>
auto bodyRates(StateVec<T>& x) { return x.template segment<3>(sx::kOmega); }
template <typename T>
auto bodyRates(const StateVec<T>& x) { return x.template segment<3>(sx::kOmega); }
template <typename T>
void bodyRates(const StateVec<T>&&) = delete;

/// [omega_a, omega_e, omega_r], rad/s.
template <typename T>
auto surfaceRates(InputVec<T>& u) { return u.template segment<3>(su::kSurfaceRates); }
template <typename T>
auto surfaceRates(const InputVec<T>& u) { return u.template segment<3>(su::kSurfaceRates); }
template <typename T>
void surfaceRates(const InputVec<T>&&) = delete;

/// u_t in [0, 1].
template <typename T>
T& throttle(InputVec<T>& u) { return u[su::kThrottle]; }
template <typename T>
const T& throttle(const InputVec<T>& u) { return u[su::kThrottle]; }
template <typename T>
void throttle(const InputVec<T>&&) = delete;

}  // namespace aerobat::core
