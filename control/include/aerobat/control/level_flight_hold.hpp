#pragma once
/// \file level_flight_hold.hpp
/// What the controller flies when it has no valid TVLQR policy: level flight at trim speed.
///
/// An infinite-horizon LQR about level trim (A, B the dynamics' Jacobians at the trim; Q and
/// R the mission's `control:` weights), its gain solved once at construction. The reference
/// is the straight, level line from where the vehicle was when the hold began, along its
/// heading then, at trim speed; position and yaw errors are taken in that heading's frame, so
/// the one gain (computed at yaw 0) serves every heading. With `turn_s` > 0 (control.hold_turn_s)
/// the reference first keeps turning at the yaw rate the vehicle had when the hold began (at
/// most `max_turn_rate`) for `turn_s`, along the arc of that rate at trim speed, then goes
/// straight along the heading it reached: a policy that runs out in a corner (the planner failed
/// for a few cycles) leaves the vehicle turning with the corner, not flying level into its outer
/// wall. A hold after a policy that carries an exit heading (TvlqrPolicy::exit_heading_rad, the
/// clearest heading from the plan's end that the planner found in its map, planner.exit_clear_m)
/// instead turns toward that heading at `max_turn_rate`, then goes straight along it (turnTo()).
/// If the LQR cannot be solved for an airframe (or there is no trim), the hold falls back to
/// trim throttle with the surfaces servoed to their trim deflections (servoCommand).
///
/// Threads: construction on any thread before the run; command() from the control task only.

#include <Eigen/Core>

#include "aerobat/control/tvlqr.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::control {

/// A hold's turn: the reference turns at `rate` (rad/s) for `duration_s`, then goes straight.
struct HoldTurn {
  double rate = 0.0;
  double duration_s = 0.0;
};

/// Level trim and the weights of the hold.
struct LevelFlightHoldOptions {
  core::StateVector x_trim = core::StateVector::Zero();  ///< level trim at yaw 0
  core::InputVector u_trim = core::InputVector::Zero();
  bool trim_ok = false;                                  ///< a trim exists
  core::StateVector Q_diag = core::StateVector::Ones();
  core::InputVector R_diag = core::InputVector::Ones();
  InputLimits limits;
  double turn_s = 0.0;         ///< control.hold_turn_s: keep the entry yaw rate this long (0: level at once)
  double max_turn_rate = 0.0;  ///< rad/s: the hold's yaw rate bound (trim speed / minimum turn radius)
};

class LevelFlightHold {
 public:
  /// `A`, `B`, `f` = the dynamics' Jacobians and state derivative at (x_trim, u_trim).
  LevelFlightHold(const LevelFlightHoldOptions& options, const StateMatrix& A, const InputMatrix& B,
                  const core::StateVector& f);

  /// The hold's command at `t_ns` for a hold that began at `t_hold_ns` in state `x_hold`,
  /// turning at `turn_rate` (rad/s, from entryTurnRate(); 0: level and straight at once) for
  /// the options' turn_s first. Falls back to servoCommand() when the gain is not available.
  [[nodiscard]] core::InputVector command(core::TimeNs t_ns, core::TimeNs t_hold_ns, const core::StateVector& x_hold,
                                          const core::StateVector& x, double turn_rate = 0.0) const noexcept {
    return command(t_ns, t_hold_ns, x_hold, x, HoldTurn{turn_rate, options_.turn_s});
  }
  /// The same for an explicit turn (entryTurn(), turnTo()): the rate is bounded by max_turn_rate.
  [[nodiscard]] core::InputVector command(core::TimeNs t_ns, core::TimeNs t_hold_ns, const core::StateVector& x_hold,
                                          const core::StateVector& x, const HoldTurn& turn) const noexcept;
  /// The fallback: surfaces servo to the trim deflections, trim throttle, clamped.
  [[nodiscard]] core::InputVector servoCommand(const core::StateVector& x) const noexcept;
  [[nodiscard]] const LevelFlightHoldOptions& options() const noexcept { return options_; }
  /// Whether the LQR gain was solved (any thread after construction).
  [[nodiscard]] bool hasLqr() const noexcept { return gain_ok_; }
  /// The reference yaw rate of a hold that began in `x_hold`: its yaw rate (from the Euler
  /// angles and body rates), bounded by max_turn_rate; 0 when turn_s is 0.
  [[nodiscard]] double entryTurnRate(const core::StateVector& x_hold) const noexcept;
  /// The turning hold's turn for a hold that began in `x_hold`: entryTurnRate() for turn_s.
  [[nodiscard]] HoldTurn entryTurn(const core::StateVector& x_hold) const noexcept {
    return {entryTurnRate(x_hold), options_.turn_s};
  }
  /// The turn of a hold that began in `x_hold` toward `heading_rad`: the shorter way round at
  /// max_turn_rate for |Δψ| / max_turn_rate. None (rate 0) when the heading is not finite or
  /// max_turn_rate is 0.
  [[nodiscard]] HoldTurn turnTo(const core::StateVector& x_hold, double heading_rad) const noexcept;

 private:
  LevelFlightHoldOptions options_;
  bool gain_ok_ = false;
  GainMatrix gain_ = GainMatrix::Zero();
  Eigen::Vector3d trim_velocity_W_ = Eigen::Vector3d::Zero();  ///< position rate at trim, yaw 0
};

}  // namespace aerobat::control
