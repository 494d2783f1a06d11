#pragma once
/// \file integrator.hpp
/// Fixed-step integration of FixedWingDynamics for the sim task (DESIGN.md §4: 100 Hz with RK4
/// sub-steps inside). Actuator limits live here, not in the dynamics, so that the dynamics stay
/// smooth for the optimisers:
///   - the input is clamped first (surface rates to ±limits.surface_rate_max_rad_s, throttle to
///     [throttle_min, throttle_max]);
///   - a surface rate pushing a deflection further into its limit is zeroed inside every RK4
///     stage, and the deflections are clamped after each sub-step;
///   - roll and yaw are wrapped to (-pi, pi] after each sub-step; a pitch that left
///     [-pi/2, pi/2] (a loop through the vertical) is re-expressed as the equivalent z-y-x
///     triple with pitch back in range.
/// Thread safety: free functions without state.

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"

namespace aerobat::model {

/// The input with surface rates and throttle inside the airframe's limits.
[[nodiscard]] core::InputVector clampInput(const AirframeParams& params, const core::InputVector& u);

/// The input with every surface rate that drives a deflection further past its limit zeroed.
[[nodiscard]] core::InputVector limitRatesAtStops(const AirframeParams& params, const core::StateVector& x,
                                                  const core::InputVector& u);

/// The state with deflections clamped to their limits and Euler angles wrapped (see above).
[[nodiscard]] core::StateVector enforceStateLimits(const AirframeParams& params, const core::StateVector& x);

/// Advance x by dt_s with `substeps` classical RK4 steps of dt_s / substeps, holding u and the
/// wind constant. `dt_s` > 0 and `substeps` >= 1 (asserted in debug builds).
[[nodiscard]] core::StateVector rk4Step(const FixedWingDynamics& dynamics, const core::StateVector& x,
                                        const core::InputVector& u, double dt_s, int substeps = 1,
                                        const Eigen::Vector3d& wind_W = Eigen::Vector3d::Zero());

}  // namespace aerobat::model
