#include "aerobat/control/level_flight_hold.hpp"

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

core::InputVector LevelFlightHold::command(core::TimeNs t_ns, core::TimeNs t_hold_ns, const core::StateVector& x_hold,
                                           const core::StateVector& x) const noexcept {
  if (!gain_ok_) return servoCommand(x);
  const double yaw = x_hold[core::sx::kEuler + 2];
  const Eigen::Matrix3d R_heading = core::eulerToRotation(Eigen::Vector3d(0.0, 0.0, yaw));
  const double dt_s = core::nsToSeconds(t_ns - t_hold_ns);
  // Reference: trim, at the hold's start position moved along its heading, yaw = that heading.
  core::StateVector x_ref = options_.x_trim;
  x_ref.segment<3>(core::sx::kPos) = x_hold.segment<3>(core::sx::kPos) + R_heading * trim_velocity_W_ * dt_s;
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
