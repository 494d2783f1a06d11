#include "aerobat/model/integrator.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "aerobat/core/rotation.hpp"

namespace aerobat::model {

using core::InputVector;
using core::StateVector;

InputVector clampInput(const AirframeParams& params, const InputVector& u) {
  InputVector out = u;
  for (int i = 0; i < 3; ++i) {
    const double lim = params.limits.surface_rate_max_rad_s[i];
    core::surfaceRates(out)[i] = std::clamp(core::surfaceRates(u)[i], -lim, lim);
  }
  core::throttle(out) = std::clamp(core::throttle(u), params.limits.throttle_min, params.limits.throttle_max);
  return out;
}

InputVector limitRatesAtStops(const AirframeParams& params, const StateVector& x, const InputVector& u) {
  InputVector out = u;
  for (int i = 0; i < 3; ++i) {
    const double lim = params.limits.deflection_max_rad[i];
    const double d = core::deflections(x)[i];
    double& rate = core::surfaceRates(out)[i];
    if ((d >= lim && rate > 0.0) || (d <= -lim && rate < 0.0)) rate = 0.0;
  }
  return out;
}

StateVector enforceStateLimits(const AirframeParams& params, const StateVector& x) {
  StateVector out = x;
  for (int i = 0; i < 3; ++i) {
    const double lim = params.limits.deflection_max_rad[i];
    core::deflections(out)[i] = std::clamp(core::deflections(x)[i], -lim, lim);
  }
  Eigen::Vector3d e = core::euler(out);
  const double kHalfPi = 1.57079632679489661923;
  if (std::abs(core::wrapAngle(e[1])) > kHalfPi) {
    e = core::rotationToEuler<double>(core::eulerToRotation<double>(e));
  }
  core::roll(out) = core::wrapAngle(e[0]);
  core::pitch(out) = core::wrapAngle(e[1]);
  core::yaw(out) = core::wrapAngle(e[2]);
  return out;
}

StateVector rk4Step(const FixedWingDynamics& dynamics, const StateVector& x, const InputVector& u,
                    double dt_s, int substeps, const Eigen::Vector3d& wind_W) {
  assert(dt_s > 0.0 && substeps >= 1);
  const AirframeParams& p = dynamics.params();
  const InputVector uc = clampInput(p, u);
  const double h = dt_s / static_cast<double>(substeps);
  auto f = [&](const StateVector& s) {
    return dynamics.derivative<double>(s, limitRatesAtStops(p, s, uc), wind_W);
  };
  StateVector s = x;
  for (int k = 0; k < substeps; ++k) {
    const StateVector k1 = f(s);
    const StateVector k2 = f(s + 0.5 * h * k1);
    const StateVector k3 = f(s + 0.5 * h * k2);
    const StateVector k4 = f(s + h * k3);
    s = enforceStateLimits(p, s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  }
  return s;
}

}  // namespace aerobat::model
