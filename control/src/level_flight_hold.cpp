#include "aerobat/control/level_flight_hold.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "aerobat/control/lqr.hpp"
#include "aerobat/core/rotation.hpp"

namespace aerobat::control {

namespace {
/// Surface servo gain of the fallback hold, 1/s: deflection errors close in ~0.1 s.
constexpr double kServoGain = 10.0;
}  // namespace

LevelFlightHold::LevelFlightHold(const LevelFlightHoldOptions& options, const StateMatrix& A, const InputMatrix& B,
                                 const core::StateVector& f)
    : options_(options), trim_velocity_W_(f.segment<3>(core::sx::kPos)) {
  const SquareMatrix<core::kStateDim> Q = options.Q_diag.asDiagonal();
  const SquareMatrix<core::kInputDim> R = options.R_diag.asDiagonal();
  const auto lqr = solveLqr<core::kStateDim, core::kInputDim>(A, B, Q, R);
  gain_ok_ = options.trim_ok && lqr.success && lqr.K.allFinite();
  if (gain_ok_) gain_ = lqr.K;
}

double LevelFlightHold::entryTurnRate(const core::StateVector& x_hold) const noexcept {
  if (!(options_.turn_s > 0.0)) return 0.0;
  const double phi = x_hold[core::sx::kEuler];
  const double theta = x_hold[core::sx::kEuler + 1];
  const double q = x_hold[core::sx::kOmega + 1];
  const double r = x_hold[core::sx::kOmega + 2];
  const double cos_theta = std::cos(theta);
  if (std::abs(cos_theta) < 1e-3) return 0.0;
  const double psi_dot = (q * std::sin(phi) + r * std::cos(phi)) / cos_theta;
  if (!std::isfinite(psi_dot)) return 0.0;
  return std::clamp(psi_dot, -options_.max_turn_rate, options_.max_turn_rate);
}

HoldTurn LevelFlightHold::turnTo(const core::StateVector& x_hold, double heading_rad) const noexcept {
  if (!std::isfinite(heading_rad) || !(options_.max_turn_rate > 0.0)) return {};
  const double dpsi = core::wrapAngle(heading_rad - x_hold[core::sx::kEuler + 2]);
  if (!std::isfinite(dpsi) || dpsi == 0.0) return {};
  return {std::copysign(options_.max_turn_rate, dpsi), std::abs(dpsi) / options_.max_turn_rate};
}

core::InputVector LevelFlightHold::command(core::TimeNs t_ns, core::TimeNs t_hold_ns, const core::StateVector& x_hold,
                                           const core::StateVector& x, const HoldTurn& turn) const noexcept {
  if (!gain_ok_) return servoCommand(x);
  const double yaw0 = x_hold[core::sx::kEuler + 2];
  const double dt_s = core::nsToSeconds(t_ns - t_hold_ns);
  // Reference: trim, from the hold's start position along its heading; with a turn, first along
  // the arc of the turn's yaw rate for its duration, then straight on the heading reached.
  const double rate = std::isfinite(turn.rate) ? std::clamp(turn.rate, -options_.max_turn_rate, options_.max_turn_rate) : 0.0;
  const double turn_s = std::isfinite(turn.duration_s) ? std::max(turn.duration_s, 0.0) : 0.0;
  const double t_turn = rate != 0.0 ? std::min(dt_s, turn_s) : 0.0;
  const double yaw = t_turn > 0.0 ? yaw0 + rate * t_turn : yaw0;
  Eigen::Vector3d p_ref = x_hold.segment<3>(core::sx::kPos);
  if (t_turn > 0.0) {
    // The arc of the trim velocity (its horizontal part turns, its vertical part does not).
    const Eigen::Vector2d v_h = trim_velocity_W_.head<2>();
    const double a = rate * t_turn;
    const double s_over = std::sin(a) / rate;
    const double c_over = (1.0 - std::cos(a)) / rate;
    const Eigen::Vector2d along(v_h.x() * s_over - v_h.y() * c_over, v_h.x() * c_over + v_h.y() * s_over);
    const Eigen::Matrix2d R0 = Eigen::Rotation2Dd(yaw0).toRotationMatrix();
    p_ref.head<2>() += R0 * along;
    p_ref.z() += trim_velocity_W_.z() * t_turn;
  }
  const Eigen::Matrix3d R_heading = core::eulerToRotation(Eigen::Vector3d(0.0, 0.0, yaw));
  core::StateVector x_ref = options_.x_trim;
  x_ref.segment<3>(core::sx::kPos) = p_ref + R_heading * trim_velocity_W_ * (dt_s - t_turn);
  x_ref[core::sx::kEuler + 2] = yaw;
  core::StateVector dx = x - x_ref;
  dx.segment<3>(core::sx::kPos) = R_heading.transpose() * dx.segment<3>(core::sx::kPos);
  for (int i = 0; i < 3; ++i) dx[core::sx::kEuler + i] = core::wrapAngle(dx[core::sx::kEuler + i]);
  const core::InputVector u = gain_ * dx + options_.u_trim;
  return u.cwiseMax(options_.limits.u_min).cwiseMin(options_.limits.u_max);
}

core::InputVector LevelFlightHold::servoCommand(const core::StateVector& x) const noexcept {
  core::InputVector u;
  u.head<3>() = kServoGain * (options_.x_trim.segment<3>(core::sx::kDefl) - x.segment<3>(core::sx::kDefl));
  u[3] = options_.u_trim[3];
  return u.cwiseMax(options_.limits.u_min).cwiseMin(options_.limits.u_max);
}

}  // namespace aerobat::control
