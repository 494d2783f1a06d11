#include "aerobat/control/tvlqr_policy.hpp"

#include <algorithm>
#include <cmath>

#include "aerobat/core/rotation.hpp"

namespace aerobat::control {

core::StateVector stateError(const core::StateVector& x, const core::StateVector& x0) {
  core::StateVector dx = x - x0;
  for (int i = 0; i < 3; ++i) {
    core::euler(dx)[i] = core::wrapAngle(core::euler(dx)[i]);
  }
  return dx;
}

GainMatrix TvlqrPolicy::gainAt(core::TimeNs t_ns) const {
  if (gains.size() == 1 || gain_dt_s <= 0.0) return gains.front();
  const double s = std::clamp(core::nsToSeconds(t_ns - t_gain_start_ns) / gain_dt_s, 0.0,
                              static_cast<double>(gains.size() - 1));
  const auto k = std::min(static_cast<std::size_t>(std::floor(s)), gains.size() - 2);
  const double tau = s - static_cast<double>(k);
  return (1.0 - tau) * gains[k] + tau * gains[k + 1];
}

core::InputVector TvlqrPolicy::evaluate(core::TimeNs t_ns, const core::StateVector& x,
                                        const InputLimits& limits) const {
  const core::StateVector dx = stateError(x, nominal.stateAt(t_ns));
  const core::InputVector u = gainAt(t_ns) * dx + nominal.inputAt(t_ns);
  return u.cwiseMax(limits.u_min).cwiseMin(limits.u_max);
}

}  // namespace aerobat::control
