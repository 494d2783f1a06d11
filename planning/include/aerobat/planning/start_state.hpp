#pragma once
/// \file start_state.hpp
/// The start state of a planning cycle (thesis §4.1): the current state estimate simulated
/// forward by the planning latency under the command the controller will apply meanwhile —
/// the current TVLQR policy re-evaluated at the control period, or a held input when there
/// is no valid policy — so that the new trajectory starts where the vehicle will be when it
/// takes over.

#include <Eigen/Core>

#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"

namespace aerobat::planning {

/// What the controller applies while the plan is being computed.
struct CommandModel {
  const control::TvlqrPolicy* policy = nullptr;             ///< used when non-null and valid()
  core::InputVector held_input = core::InputVector::Zero();  ///< otherwise this is held
  control::InputLimits limits;                               ///< applied to the policy's output
  double control_period_s = 0.01;                            ///< policy re-evaluated this often
};

/// x(t_now + latency) from x_now by RK4 (model::rk4Step, 2 sub-steps per control period, input
/// held over each period like the control task's zero-order hold). latency_s ≤ 0 returns x_now.
[[nodiscard]] core::StateVector predictStartState(const model::FixedWingDynamics& dynamics,
                                                  const core::StateVector& x_now, core::TimeNs t_now_ns,
                                                  double latency_s, const CommandModel& command);

}  // namespace aerobat::planning
