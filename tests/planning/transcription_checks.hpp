#pragma once
/// \file transcription_checks.hpp
/// A transcription result's constraints checked independently of the solver that produced it
/// (either backend): Hermite–Simpson defects recomputed from the dynamics (thesis eq. 4.1–4.2)
/// and clearances read from the distance field, not from the solver's model. Shared by the
/// recorded-problem tests (tests/integration/recorded_problems_test.cpp) and the Ipopt
/// backend's test.

#include <algorithm>

#include "aerobat/core/trajectory.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/planning/transcription_options.hpp"

namespace aerobat::planning::test {

/// x_c of interval [k, k+1] (thesis eq. 4.2).
inline core::StateVector collocationState(const model::FixedWingDynamics& dyn, const core::Trajectory& t,
                                          std::size_t k) {
  const core::StateVector f0 = dyn.derivative(t.x[k], t.u[k]);
  const core::StateVector f1 = dyn.derivative(t.x[k + 1], t.u[k + 1]);
  return 0.5 * (t.x[k] + t.x[k + 1]) + t.h_s / 8.0 * (f0 - f1);
}

/// Largest scaled HS defect, bound-free: recomputed from the dynamics, not the solver's model.
inline double maxScaledDefect(const model::FixedWingDynamics& dyn, const TranscriptionOptions& o,
                              const core::Trajectory& t) {
  double worst = 0.0;
  for (int k = 0; k + 1 < static_cast<int>(t.x.size()); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const core::StateVector f0 = dyn.derivative(t.x[i], t.u[i]);
    const core::StateVector f1 = dyn.derivative(t.x[i + 1], t.u[i + 1]);
    const core::StateVector xc = 0.5 * (t.x[i] + t.x[i + 1]) + t.h_s / 8.0 * (f0 - f1);
    const core::InputVector uc = 0.5 * (t.u[i] + t.u[i + 1]);
    const core::StateVector fc = dyn.derivative(xc, uc);
    const core::StateVector d = t.x[i + 1] - t.x[i] - t.h_s / 6.0 * (f0 + 4.0 * fc + f1);
    worst = std::max(worst, d.cwiseQuotient(o.defect_scale).cwiseAbs().maxCoeff());
  }
  return worst;
}

/// Smallest clearance minus the obstacle radius over knots 1..N and collocation points.
inline double minWallMargin(const model::FixedWingDynamics& dyn, const mapping::DistanceField2D& field,
                            double radius, const core::Trajectory& t) {
  double worst = 1e9;
  for (std::size_t k = 1; k < t.x.size(); ++k) {
    worst = std::min(worst, field.distance(t.x[k][0], t.x[k][1]) - radius);
    const core::StateVector xc = collocationState(dyn, t, k - 1);
    worst = std::min(worst, field.distance(xc[0], xc[1]) - radius);
  }
  return worst;
}

/// Smallest margin of z ≥ floor + r and z ≤ ceiling − r over knots 1..N and collocation points
/// (floor_m, ceiling_m as the solver used them).
inline double minFloorCeilingMargin(const model::FixedWingDynamics& dyn, const TranscriptionOptions& o,
                                    double radius, const core::Trajectory& t) {
  double worst = 1e9;
  const auto check = [&](double z) { worst = std::min({worst, z - (o.floor_m + radius), (o.ceiling_m - radius) - z}); };
  for (std::size_t k = 1; k < t.x.size(); ++k) {
    check(t.x[k][2]);
    check(collocationState(dyn, t, k - 1)[2]);
  }
  return worst;
}

}  // namespace aerobat::planning::test
