#pragma once
/// \file trim.hpp
/// Steady, wings-level, horizontal flight of the flat-plate model: the seed state for missions
/// (`start.speed`), the reference of linearisations, and `aerobat trim AIRFRAME.yaml --speed V`.
///
/// Unknowns pitch theta, elevator d_e and thrust d_t; the velocity is horizontal in W, so
/// v_B = V [cos theta, 0, sin theta] (pitch is nose-down positive with z up, so a nose-up trim
/// has theta < 0 and angle of attack alpha = -theta). Residuals v_dot_x, v_dot_z,
/// omega_dot_y = 0, solved with Ceres; the throttle follows from d(d_t)/dt = 0:
/// u_t = -a_t d_t / b_t, which must lie within the throttle limits. Several starting angles of
/// attack are tried and the converged solution with the smallest angle of attack (the front
/// side of the flat-plate lift curve) is returned.

#include <string>

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/model/airframe.hpp"

namespace aerobat::model {

/// Outcome of trimLevelFlight. On failure `message` says why and the numbers are the best
/// attempt (not a trim).
struct TrimResult {
  bool success = false;
  std::string message;
  std::string airframe;
  double airspeed_mps = 0.0;
  double pitch_rad = 0.0;                           ///< theta (negative = nose up)
  double angle_of_attack_rad = 0.0;                 ///< -theta for level flight
  double elevator_rad = 0.0;                        ///< d_e
  double throttle = 0.0;                            ///< u_t
  double thrust_N = 0.0;                            ///< d_t
  double residual_norm = 0.0;                       ///< |x_dot| over everything but the position rates
  core::StateVector x = core::StateVector::Zero();  ///< at the origin, yaw 0
  core::InputVector u = core::InputVector::Zero();

  /// The trimmed state flying from `p_W` with heading `yaw_rad` (level flight is yaw-invariant).
  [[nodiscard]] core::StateVector stateAt(const Eigen::Vector3d& p_W, double yaw_rad) const;
};

/// Trim for level flight at `airspeed_mps` (no wind). Never throws for a valid airframe; a
/// speed without a trim (too slow for the thrust, elevator or throttle limits) gives
/// success = false and the reason.
[[nodiscard]] TrimResult trimLevelFlight(const AirframeParams& params, double airspeed_mps);

/// Human-readable multi-line report of a trim (for the `aerobat trim` command).
[[nodiscard]] std::string formatTrim(const TrimResult& trim);

}  // namespace aerobat::model
