#include "aerobat/planning/g2cbs_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace aerobat::planning {
namespace {

using V = Eigen::Vector3d;

SmoothingOptions opts(double kappa_max = 2.0) {
  SmoothingOptions o;
  o.kappa_max = kappa_max;
  return o;
}

/// Largest curvature over a piece, sampled every du.
double sampledMaxCurvature(const PathPiece& p, double du = 1e-3) {
  double k = 0.0;
  for (double u = 0.0; u <= 1.0 + 1e-12; u += du) k = std::max(k, p.curvature(std::min(u, 1.0)));
  return k;
}

/// Position, tangent and curvature agree where consecutive pieces meet.
void expectG2Joins(const SmoothedPath& path) {
  const auto& pcs = path.pieces();
  for (std::size_t i = 0; i + 1 < pcs.size(); ++i) {
    EXPECT_LT((pcs[i].position(1.0) - pcs[i + 1].position(0.0)).norm(), 1e-12) << "join " << i;
    EXPECT_GT(pcs[i].tangent(1.0).dot(pcs[i + 1].tangent(0.0)), 1.0 - 1e-12) << "join " << i;
    EXPECT_NEAR(pcs[i].curvature(1.0), pcs[i + 1].curvature(0.0), 1e-9) << "join " << i;
  }
}

TEST(G2cbsSmoother, ConstantsMatchThePaper) {
  EXPECT_NEAR(g2cbs::kC2, 0.5798, 1e-4);
  EXPECT_NEAR(g2cbs::kC3, 0.3460, 1e-4);
  EXPECT_NEAR(g2cbs::kC4, 1.1226, 1e-4);
}

TEST(G2cbsSmoother, RightAngleCornerIsG2AndReachesKappaMax) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{0, 0, 1}, {5, 0, 1}, {5, 5, 1}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.corners().size(), 1U);
  const CornerInfo& c = path.corners()[0];
  EXPECT_FALSE(c.shrunk);
  EXPECT_FALSE(c.straight);
  EXPECT_NEAR(c.turn_angle_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(c.d_m, g2cbs::designDistance(std::numbers::pi / 4, 2.0), 1e-12);
  EXPECT_LE(c.kappa_peak, 2.0);
  EXPECT_GT(c.kappa_peak, 2.0 * (1.0 - 1e-3));
  // line, spiral, spiral, line
  ASSERT_EQ(path.pieces().size(), 4U);
  EXPECT_EQ(path.pieces()[1].kind, PathPiece::Kind::kSpiral);
  EXPECT_EQ(path.pieces()[2].kind, PathPiece::Kind::kSpiral);
  EXPECT_NEAR(path.pieces()[1].curvature(0.0), 0.0, 1e-12);  // spirals leave the lines at κ = 0
  EXPECT_NEAR(path.pieces()[2].curvature(1.0), 0.0, 1e-12);
  expectG2Joins(path);
  for (const auto& p : path.pieces()) EXPECT_LE(sampledMaxCurvature(p), 2.0 + 1e-9);
  // Symmetric about the bisector: both spirals have the same length.
  EXPECT_NEAR(path.pieces()[1].length_m, path.pieces()[2].length_m, 1e-9);
  EXPECT_LT(path.length(), 10.0);  // cuts the corner
}

TEST(G2cbsSmoother, PeakCurvatureIsKappaMaxForAllTurnAngles) {
  for (const double kappa_max : {0.5, 2.0, 5.0}) {
    const G2cbsSmoother smoother(opts(kappa_max));
    for (const double deg : {2.0, 10.0, 45.0, 90.0, 135.0, 170.0}) {
      const double g = deg * std::numbers::pi / 180.0;
      const double len = 2000.0;  // long enough for d at 170 deg and kappa_max = 0.5 (~294 m)
      const std::vector<V> w = {{-len, 0, 0}, {0, 0, 0}, {len * std::cos(g), len * std::sin(g), 0}};
      const SmoothedPath path = smoother.smooth(w);
      ASSERT_EQ(path.corners().size(), 1U);
      const CornerInfo& c = path.corners()[0];
      ASSERT_FALSE(c.shrunk) << deg;
      EXPECT_NEAR(c.turn_angle_rad, g, 1e-9);
      EXPECT_LE(c.kappa_peak, kappa_max) << deg;
      EXPECT_GT(c.kappa_peak, kappa_max * (1.0 - 1e-3)) << deg;
      double sampled = 0.0;
      for (const auto& p : path.pieces()) sampled = std::max(sampled, sampledMaxCurvature(p, 1e-4));
      EXPECT_LE(sampled, c.kappa_peak * (1.0 + 1e-9)) << deg << ": reported peak is the maximum";
      EXPECT_GT(sampled, c.kappa_peak * (1.0 - 1e-6)) << deg;
      // The peak is (within 1e-4) the curvature where the two spirals meet.
      EXPECT_NEAR(path.pieces()[1].curvature(1.0), c.kappa_peak, 1e-4 * c.kappa_peak) << deg;
      expectG2Joins(path);
    }
  }
}

TEST(G2cbsSmoother, CurvatureHasNoJumpsAlongArcLength) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{0, 0, 1}, {6, 0, 1}, {6, 6, 1.5}, {0, 9, 1.5}, {-4, 2, 1}};
  const SmoothedPath path = smoother.smooth(w);
  // Largest change of κ between consecutive samples ~step apart (arc length). For a
  // continuous κ(s) it shrinks with the step; a jump would stay ~κ_max at any step.
  const auto worstStep = [&](double step) {
    double prev = 0.0;
    double worst = 0.0;
    for (const auto& p : path.pieces()) {
      const int n = std::max(2, static_cast<int>(std::ceil(p.length_m / step)));
      for (int i = 0; i <= n; ++i) {
        const double k = p.curvature(static_cast<double>(i) / n);
        worst = std::max(worst, std::abs(k - prev));
        prev = k;
      }
    }
    EXPECT_NEAR(prev, 0.0, 1e-12);  // ends on a line
    return worst;
  };
  const double coarse = worstStep(0.005);
  const double fine = worstStep(0.0005);
  EXPECT_LT(coarse, 0.2);
  EXPECT_LT(fine, 0.2 * coarse);  // ~linear in the step: no discontinuity
  expectG2Joins(path);
  for (const auto& c : path.corners()) {
    EXPECT_FALSE(c.shrunk);
    EXPECT_LE(c.kappa_peak, 2.0);
  }
}

TEST(G2cbsSmoother, EndpointsAndEndTangentsMatchThePolyline) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{1, 2, 1}, {7, 3, 1.2}, {8, 9, 1.8}, {2, 12, 1.1}};
  const SmoothedPath path = smoother.smooth(w);
  EXPECT_LT((path.start() - w.front()).norm(), 1e-12);
  EXPECT_LT((path.end() - w.back()).norm(), 1e-12);
  EXPECT_GT(path.startTangent().dot((w[1] - w[0]).normalized()), 1.0 - 1e-12);
  EXPECT_GT(path.endTangent().dot((w[3] - w[2]).normalized()), 1.0 - 1e-12);
  EXPECT_EQ(path.corners().size(), 2U);
}

TEST(G2cbsSmoother, ThreeDimensionalCornersStayInTheirPlane) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{0, 0, 0}, {4, 1, 2}, {5, 5, -1}, {9, 4, 3}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.corners().size(), 2U);
  for (const auto& piece : path.pieces()) {
    if (piece.kind != PathPiece::Kind::kSpiral) continue;
    const CornerInfo& c = path.corners()[static_cast<std::size_t>(piece.corner)];
    const std::size_t i = c.waypoint;
    const V n = (w[i - 1] - w[i]).cross(w[i + 1] - w[i]).normalized();
    EXPECT_NEAR(std::abs(n.dot(c.normal_W)), 1.0, 1e-12);
    for (const auto& cp : piece.ctrl) EXPECT_NEAR(n.dot(cp - w[i]), 0.0, 1e-12);
    for (double u = 0.0; u <= 1.0; u += 0.05) EXPECT_NEAR(n.dot(piece.position(u) - w[i]), 0.0, 1e-12);
  }
  expectG2Joins(path);
}

TEST(G2cbsSmoother, StraightPolylinePassesUnchanged) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{0, 0, 0}, {1, 1, 1}, {3, 3, 3}, {3.5, 3.5, 3.5}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.pieces().size(), 3U);
  for (std::size_t i = 0; i < path.pieces().size(); ++i) {
    const auto& p = path.pieces()[i];
    EXPECT_EQ(p.kind, PathPiece::Kind::kLine);
    EXPECT_LT((p.ctrl[0] - w[i]).norm(), 1e-12);
    EXPECT_LT((p.ctrl[3] - w[i + 1]).norm(), 1e-12);
  }
  for (const auto& c : path.corners()) EXPECT_TRUE(c.straight);
  EXPECT_NEAR(path.length(), (w.back() - w.front()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(path.maxCurvature(), 0.0);
}

TEST(G2cbsSmoother, NearlyStraightCornerGetsNoSpiral) {
  const G2cbsSmoother smoother(opts());
  const double g = 1e-4;  // below the 1e-3 rad default threshold
  const std::vector<V> w = {{-5, 0, 0}, {0, 0, 0}, {5 * std::cos(g), 5 * std::sin(g), 0}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.corners().size(), 1U);
  EXPECT_TRUE(path.corners()[0].straight);
  for (const auto& p : path.pieces()) EXPECT_EQ(p.kind, PathPiece::Kind::kLine);
  EXPECT_LT((path.pieces()[0].ctrl[3] - w[1]).norm(), 1e-12);  // still passes through the waypoint
}

TEST(G2cbsSmoother, ShrinksDToFitShortSegmentsAndReportsHigherCurvature) {
  const G2cbsSmoother smoother(opts());
  // Two right-angle corners 1 m apart: each may use only 0.5 m of the shared segment
  // (d_design = 0.79 m at kappa_max = 2).
  const std::vector<V> w = {{0, 0, 1}, {3, 0, 1}, {3, 1, 1}, {6, 1, 1}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.corners().size(), 2U);
  for (const auto& c : path.corners()) {
    EXPECT_TRUE(c.shrunk);
    EXPECT_NEAR(c.d_m, 0.5, 1e-12);
    EXPECT_GT(c.d_design_m, 0.5);
    EXPECT_GT(c.kappa_peak, 2.0);
    EXPECT_NEAR(c.kappa_peak, 2.0 * c.d_design_m / c.d_m, 2.0 * 1e-3 * c.d_design_m / c.d_m);  // κ ∝ 1/d
  }
  double sampled = 0.0;
  for (const auto& p : path.pieces()) sampled = std::max(sampled, sampledMaxCurvature(p, 1e-4));
  EXPECT_NEAR(sampled, path.maxCurvature(), 1e-6 * path.maxCurvature());
  expectG2Joins(path);
  // The corners do not overlap: arc length is monotone and the spirals of corner 0 end no
  // further than the middle of the shared segment.
  const auto& pcs = path.pieces();
  for (const auto& p : pcs) {
    if (p.corner == 0) {
      EXPECT_LE(p.ctrl[0].y(), 0.5 + 1e-12);
      EXPECT_LE(p.ctrl[3].y(), 0.5 + 1e-12);
    }
  }
}

TEST(G2cbsSmoother, EndSegmentsMayBeUsedWhole) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{0, 0, 0}, {0.5, 0, 0}, {0.5, 0.5, 0}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.corners().size(), 1U);
  EXPECT_TRUE(path.corners()[0].shrunk);
  EXPECT_NEAR(path.corners()[0].d_m, 0.5, 1e-12);
  ASSERT_EQ(path.pieces().size(), 2U);  // the lines vanished; two spirals remain
  EXPECT_LT((path.start() - w.front()).norm(), 1e-12);
  EXPECT_LT((path.end() - w.back()).norm(), 1e-12);
  EXPECT_GT(path.startTangent().dot(V::UnitX()), 1.0 - 1e-12);
  EXPECT_GT(path.endTangent().dot(V::UnitY()), 1.0 - 1e-12);
}

TEST(G2cbsSmoother, HairpinStaysFinite) {
  const G2cbsSmoother smoother(opts());
  const std::vector<V> w = {{0, 0, 0}, {5, 0, 0}, {0, 1e-9, 0}};
  const SmoothedPath path = smoother.smooth(w);
  ASSERT_EQ(path.corners().size(), 1U);
  for (const auto& p : path.pieces()) {
    for (const auto& cp : p.ctrl) EXPECT_TRUE(cp.allFinite());
    EXPECT_TRUE(std::isfinite(p.length_m));
  }
  EXPECT_GT(path.maxCurvature(), 2.0);
}

TEST(G2cbsSmoother, DegenerateInputs) {
  const G2cbsSmoother smoother(opts());
  EXPECT_TRUE(smoother.smooth({}).empty());
  const SmoothedPath point = smoother.smooth({V(1, 2, 3), V(1, 2, 3)});
  EXPECT_TRUE(point.empty());
  EXPECT_EQ(point.start(), V(1, 2, 3));
  EXPECT_EQ(point.end(), V(1, 2, 3));
  const SmoothedPath line = smoother.smooth({V(0, 0, 0), V(0, 0, 0), V(2, 0, 0)});
  ASSERT_EQ(line.pieces().size(), 1U);
  EXPECT_NEAR(line.length(), 2.0, 1e-12);
}

}  // namespace
}  // namespace aerobat::planning
