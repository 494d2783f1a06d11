#pragma once
/// \file trajectory.hpp
/// A direct-transcription trajectory: knots x_k, u_k with their state derivatives
/// xdot_k = f(x_k, u_k), a uniform step h and a start time. States between knots follow the
/// cubic Hermite spline and inputs the first-order hold of Hermite–Simpson collocation
/// (thesis eq. 4.2): at mid-interval the spline gives exactly x_c,k and u_c,k.

#include <vector>

#include "aerobat/core/time.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::core {

struct Trajectory {
  TimeNs t_start_ns = 0;
  double h_s = 0.0;                  ///< knot spacing, s
  std::vector<StateVector> x;        ///< N+1 knot states
  std::vector<InputVector> u;        ///< N+1 knot inputs
  std::vector<StateVector> xdot;     ///< N+1 state derivatives f(x_k, u_k)
  bool feasible = false;             ///< defects and obstacle violation below tolerance

  [[nodiscard]] bool empty() const noexcept { return x.empty(); }
  [[nodiscard]] int intervals() const noexcept { return x.empty() ? 0 : static_cast<int>(x.size()) - 1; }
  [[nodiscard]] double durationS() const noexcept { return h_s * intervals(); }
  [[nodiscard]] TimeNs tEndNs() const noexcept { return t_start_ns + secondsToNs(durationS()); }

  /// State at time t (clamped to the trajectory's span).
  [[nodiscard]] StateVector stateAt(TimeNs t_ns) const;
  /// Input at time t (first-order hold, clamped to the span).
  [[nodiscard]] InputVector inputAt(TimeNs t_ns) const;
  /// Time derivative of the Hermite spline at t.
  [[nodiscard]] StateVector stateRateAt(TimeNs t_ns) const;

 private:
  /// Interval index and normalised time tau in [0, 1] for t.
  void locate(TimeNs t_ns, int& k, double& tau) const;
};

}  // namespace aerobat::core
