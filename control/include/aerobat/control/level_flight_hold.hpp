#pragma once
/// \file level_flight_hold.hpp
/// What the controller flies when it has no valid TVLQR policy: level flight at trim speed.
///
/// An infinite-horizon LQR about level trim (A, B the dynamics' Jacobians at the trim; Q and
/// R the mission's `control:` weights), its gain solved once at construction. The reference
/// is the straight, level line from where the vehicle was when the hold began, along its
/// heading then, at trim speed; position and yaw errors are taken in that heading's frame, so
/// the one gain (computed at yaw 0) serves every heading. If the LQR cannot be solved for an
/// airframe (or there is no trim), the hold falls back to trim throttle with the surfaces
/// servoed to their trim deflections (servoCommand).
///
/// Threads: construction on any thread before the run; command() from the control task only.

#include <Eigen/Core>

#include "aerobat/control/tvlqr.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::control {

/// Level trim and the weights of the hold.
struct LevelFlightHoldOptions {
  core::StateVector x_trim = core::StateVector::Zero();  ///< level trim at yaw 0
  core::InputVector u_trim = core::InputVector::Zero();
  bool trim_ok = false;                                  ///< a trim exists
  core::StateVector Q_diag = core::StateVector::Ones();
  core::InputVector R_diag = core::InputVector::Ones();
  InputLimits limits;
};

class LevelFlightHold {
 public:
  /// `A`, `B`, `f` = the dynamics' Jacobians and state derivative at (x_trim, u_trim).
  LevelFlightHold(const LevelFlightHoldOptions& options, const StateMatrix& A, const InputMatrix& B,
                  const core::StateVector& f);

  /// The hold's command at `t_ns` for a hold that began at `t_hold_ns` in state `x_hold`.
  /// Falls back to servoCommand() when the gain is not available.
  [[nodiscard]] core::InputVector command(core::TimeNs t_ns, core::TimeNs t_hold_ns, const core::StateVector& x_hold,
                                          const core::StateVector& x) const noexcept;
  /// The fallback: surfaces servo to the trim deflections, trim throttle, clamped.
  [[nodiscard]] core::InputVector servoCommand(const core::StateVector& x) const noexcept;
  /// Whether the LQR gain was solved (any thread after construction).
  [[nodiscard]] bool hasLqr() const noexcept { return gain_ok_; }

 private:
  LevelFlightHoldOptions options_;
  bool gain_ok_ = false;
  GainMatrix gain_ = GainMatrix::Zero();
  Eigen::Vector3d trim_velocity_W_ = Eigen::Vector3d::Zero();  ///< position rate at trim, yaw 0
};

}  // namespace aerobat::control
