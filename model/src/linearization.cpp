#include "aerobat/model/linearization.hpp"

#include <ceres/jet.h>

namespace aerobat::model {

namespace {
// f does not depend on the position (the wind is uniform), so the three position columns
// of A are zero and the Jet only carries the other 13 states and the 4 inputs (cheaper than
// 20 derivatives: docs/benchmarks.md, costs quoted in code comments;
// tests/model/linearization_test.cpp checks A against finite differences, position columns
// included).
constexpr int kFirst = core::sx::kEuler;
constexpr int kFree = core::kStateDim - kFirst + core::kInputDim;  // 17
using Jet = ceres::Jet<double, kFree>;
}  // namespace

void derivativeAndJacobian(const FixedWingDynamics& dynamics, const core::StateVector& x,
                           const core::InputVector& u, core::StateVector& f, StateInputJacobian& F) {
  core::StateVec<Jet> xj;
  core::InputVec<Jet> uj;
  for (int i = 0; i < kFirst; ++i) xj[i] = Jet(x[i]);
  for (int i = kFirst; i < core::kStateDim; ++i) xj[i] = Jet(x[i], i - kFirst);
  for (int i = 0; i < core::kInputDim; ++i) uj[i] = Jet(u[i], core::kStateDim - kFirst + i);
  const core::StateVec<Jet> fj = dynamics.derivative<Jet>(xj, uj);
  F.leftCols<kFirst>().setZero();
  for (int r = 0; r < core::kStateDim; ++r) {
    f[r] = fj[r].a;
    F.block<1, kFree>(r, kFirst) = fj[r].v.transpose();
  }
}

void linearize(const FixedWingDynamics& dynamics, const core::StateVector& x, const core::InputVector& u,
               StateMatrix& A, InputMatrix& B, core::StateVector* f) {
  core::StateVector fx;
  StateInputJacobian F;
  derivativeAndJacobian(dynamics, x, u, fx, F);
  A = F.leftCols<core::kStateDim>();
  B = F.rightCols<core::kInputDim>();
  if (f != nullptr) *f = fx;
}

Linearization makeLinearization(const FixedWingDynamics& dynamics) {
  return [&dynamics](const core::StateVector& x, const core::InputVector& u, StateMatrix& A,
                     InputMatrix& B) { linearize(dynamics, x, u, A, B); };
}

}  // namespace aerobat::model
