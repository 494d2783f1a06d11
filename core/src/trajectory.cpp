#include "aerobat/core/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace aerobat::core {

void Trajectory::locate(TimeNs t_ns, int& k, double& tau) const {
  const int n = intervals();
  if (n == 0 || h_s <= 0.0) {
    k = 0;
    tau = 0.0;
    return;
  }
  const double s = std::clamp(nsToSeconds(t_ns - t_start_ns) / h_s, 0.0, static_cast<double>(n));
  k = std::min(static_cast<int>(std::floor(s)), n - 1);
  tau = s - k;
}

StateVector Trajectory::stateAt(TimeNs t_ns) const {
  if (x.size() == 1) return x.front();
  int k = 0;
  double tau = 0.0;
  locate(t_ns, k, tau);
  const double t2 = tau * tau, t3 = t2 * tau;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + tau;
  const double h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  return h00 * x[k] + h10 * h_s * xdot[k] + h01 * x[k + 1] + h11 * h_s * xdot[k + 1];
}

StateVector Trajectory::stateRateAt(TimeNs t_ns) const {
  if (x.size() == 1) return xdot.front();
  int k = 0;
  double tau = 0.0;
  locate(t_ns, k, tau);
  const double t2 = tau * tau;
  const double d00 = 6 * t2 - 6 * tau, d10 = 3 * t2 - 4 * tau + 1;
  const double d01 = -6 * t2 + 6 * tau, d11 = 3 * t2 - 2 * tau;
  return (d00 * x[k] + d01 * x[k + 1]) / h_s + d10 * xdot[k] + d11 * xdot[k + 1];
}

InputVector Trajectory::inputAt(TimeNs t_ns) const {
  if (u.size() == 1) return u.front();
  int k = 0;
  double tau = 0.0;
  locate(t_ns, k, tau);
  return (1.0 - tau) * u[k] + tau * u[k + 1];
}

}  // namespace aerobat::core
