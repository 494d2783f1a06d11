#pragma once
/// \file tvlqr_policy.hpp
/// A time-varying linear feedback policy u = K(t) (x − x0(t)) + u0(t) (thesis eq. 4.3) around
/// a direct-transcription trajectory, with the gains sampled on a uniform time grid.
/// Produced by the planning task (TVLQR gain computation), evaluated by the control task.

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/time.hpp"
#include "aerobat/core/trajectory.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::control {

using GainMatrix = Eigen::Matrix<double, core::kInputDim, core::kStateDim>;

/// Input limits applied after the feedback law.
struct InputLimits {
  core::InputVector u_min = (core::InputVector() << -10.0, -10.0, -10.0, 0.0).finished();
  core::InputVector u_max = (core::InputVector() << 10.0, 10.0, 10.0, 1.0).finished();
};

struct TvlqrPolicy {
  core::Trajectory nominal;           ///< x0(t), u0(t)
  core::TimeNs t_gain_start_ns = 0;   ///< time of gains.front()
  double gain_dt_s = 0.0;             ///< spacing of the gain samples
  std::vector<GainMatrix> gains;      ///< K(t) samples (u = K (x - x0) + u0)
  std::uint64_t seq = 0;              ///< planning cycle that produced it
  /// The clearest heading from the nominal's end in the planner's map (rad; NaN: none, the
  /// default, planner.exit_clear_m 0): a hold that follows this policy turns to it
  /// (LevelFlightHold::turnTo).
  double exit_heading_rad = std::numeric_limits<double>::quiet_NaN();

  [[nodiscard]] bool valid() const noexcept { return !nominal.empty() && !gains.empty(); }
  [[nodiscard]] core::TimeNs tStartNs() const noexcept { return nominal.t_start_ns; }
  [[nodiscard]] core::TimeNs tEndNs() const noexcept { return nominal.tEndNs(); }

  /// K at time t: linear interpolation between samples, clamped to the span.
  [[nodiscard]] GainMatrix gainAt(core::TimeNs t_ns) const;

  /// u = K(t)(x − x0(t)) + u0(t), clamped to limits (thesis eq. 4.3). Yaw error is wrapped.
  [[nodiscard]] core::InputVector evaluate(core::TimeNs t_ns, const core::StateVector& x,
                                           const InputLimits& limits) const;
};

/// State error x − x0 with the Euler angles wrapped to (−π, π].
[[nodiscard]] core::StateVector stateError(const core::StateVector& x, const core::StateVector& x0);

}  // namespace aerobat::control
