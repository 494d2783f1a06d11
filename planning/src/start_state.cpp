#include "aerobat/planning/start_state.hpp"

#include <algorithm>
#include <cmath>

#include "aerobat/model/integrator.hpp"

namespace aerobat::planning {

core::StateVector predictStartState(const model::FixedWingDynamics& dynamics, const core::StateVector& x_now,
                                    core::TimeNs t_now_ns, double latency_s, const CommandModel& command) {
  if (!(latency_s > 0.0)) return x_now;
  const double period = command.control_period_s > 0.0 ? command.control_period_s : latency_s;
  const int steps = std::max(1, static_cast<int>(std::ceil(latency_s / period - 1e-9)));
  const double dt = latency_s / steps;
  const bool use_policy = command.policy != nullptr && command.policy->valid();
  core::StateVector x = x_now;
  for (int i = 0; i < steps; ++i) {
    const core::TimeNs t = t_now_ns + core::secondsToNs(i * dt);
    const core::InputVector u = use_policy ? command.policy->evaluate(t, x, command.limits) : command.held_input;
    x = model::rk4Step(dynamics, x, u, dt, 2);
  }
  return x;
}

}  // namespace aerobat::planning
