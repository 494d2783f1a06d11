#include "aerobat/model/linearization.hpp"

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "aerobat/model/airframe.hpp"
#include "aerobat/model/trim.hpp"

namespace aerobat::model {
namespace {

namespace sx = core::sx;

model::AirframeParams edge540() {
  const char* env = std::getenv("AEROBAT_SOURCE_DIR");
  const std::filesystem::path root =
      env ? std::filesystem::path(env) : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
  return model::loadAirframe(root / "config/airframes/edge540.yaml");
}

/// Central differences of f with a step scaled to each variable.
void finiteDifferences(const model::FixedWingDynamics& dyn, const core::StateVector& x, const core::InputVector& u,
                       StateMatrix& A, InputMatrix& B) {
  for (int i = 0; i < core::kStateDim; ++i) {
    const double e = 1e-6 * std::max(1.0, std::abs(x[i]));
    core::StateVector xp = x, xm = x;
    xp[i] += e;
    xm[i] -= e;
    A.col(i) = (dyn.derivative<double>(xp, u) - dyn.derivative<double>(xm, u)) / (2.0 * e);
  }
  for (int i = 0; i < core::kInputDim; ++i) {
    const double e = 1e-6 * std::max(1.0, std::abs(u[i]));
    core::InputVector up = u, um = u;
    up[i] += e;
    um[i] -= e;
    B.col(i) = (dyn.derivative<double>(x, up) - dyn.derivative<double>(x, um)) / (2.0 * e);
  }
}

void expectMatchesFiniteDifferences(const model::FixedWingDynamics& dyn, const core::StateVector& x,
                                    const core::InputVector& u) {
  StateMatrix A, A_fd;
  InputMatrix B, B_fd;
  core::StateVector f;
  linearize(dyn, x, u, A, B, &f);
  finiteDifferences(dyn, x, u, A_fd, B_fd);
  EXPECT_LT((f - dyn.derivative<double>(x, u)).cwiseAbs().maxCoeff(), 1e-12);
  const double scale_a = std::max(1.0, A_fd.cwiseAbs().maxCoeff());
  const double scale_b = std::max(1.0, B_fd.cwiseAbs().maxCoeff());
  EXPECT_LT((A - A_fd).cwiseAbs().maxCoeff() / scale_a, 1e-6) << "A:\n" << A << "\nFD:\n" << A_fd;
  EXPECT_LT((B - B_fd).cwiseAbs().maxCoeff() / scale_b, 1e-6);
  // The dynamics do not depend on position.
  EXPECT_EQ(A.leftCols<3>().cwiseAbs().maxCoeff(), 0.0);
}

TEST(Linearization, MatchesCentralDifferencesAtTrim) {
  const model::AirframeParams a = edge540();
  const model::FixedWingDynamics dyn(a);
  const model::TrimResult t = model::trimLevelFlight(a, 6.0);
  ASSERT_TRUE(t.success);
  expectMatchesFiniteDifferences(dyn, t.stateAt(Eigen::Vector3d(1, 2, 1.5), 0.7), t.u);
}

TEST(Linearization, MatchesCentralDifferencesInAManoeuvre) {
  const model::AirframeParams a = edge540();
  const model::FixedWingDynamics dyn(a);
  const model::TrimResult t = model::trimLevelFlight(a, 6.0);
  core::StateVector x = t.x;
  x.segment<3>(sx::kEuler) << 0.6, -0.4, 2.0;
  x.segment<3>(sx::kOmega) << 2.0, -1.0, 0.5;
  x.segment<3>(sx::kDefl) << 0.2, -0.3, 0.1;
  x[sx::kVel + 1] = 1.0;
  x[sx::kVel + 2] = -0.8;
  core::InputVector u = t.u;
  u.head<3>() << 3.0, -2.0, 1.0;
  expectMatchesFiniteDifferences(dyn, x, u);
}

TEST(Linearization, CallableForTvlqrGivesTheSameMatrices) {
  const model::AirframeParams a = edge540();
  const model::FixedWingDynamics dyn(a);
  const model::TrimResult t = model::trimLevelFlight(a, 7.0);
  const Linearization lin = makeLinearization(dyn);
  StateMatrix A1, A2;
  InputMatrix B1, B2;
  lin(t.x, t.u, A1, B1);
  linearize(dyn, t.x, t.u, A2, B2);
  EXPECT_EQ(A1, A2);
  EXPECT_EQ(B1, B2);
}

}  // namespace
}  // namespace aerobat::model
