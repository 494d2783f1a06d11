#include "aerobat/planning/path_timed.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/planning/g2cbs_smoother.hpp"

namespace aerobat::planning {
namespace {

using V = Eigen::Vector3d;

SpeedOptions speed(double v_max = 5.0, double v_min = 2.0, double gain = 1.0, double ds = 0.02) {
  SpeedOptions s;
  s.v_max_mps = v_max;
  s.v_min_mps = v_min;
  s.curvature_gain = gain;
  s.sample_ds_m = ds;
  return s;
}

SmoothedPath hallwayPath() {
  const G2cbsSmoother smoother(SmoothingOptions{});
  return smoother.smooth({V(0, 0, 1.5), V(8, 0, 1.5), V(8, 6, 1.8), V(2, 9, 1.2)});
}

/// ∫ ds / v(κ) computed independently: Simpson's rule in u on every piece.
double referenceDuration(const SmoothedPath& path, const SpeedOptions& s) {
  const auto v = [&](double k) { return std::max(s.v_min_mps, s.v_max_mps - s.curvature_gain * k); };
  double t = 0.0;
  for (const auto& p : path.pieces()) {
    constexpr int n = 4000;  // even
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      sum += w * p.firstDerivative(u).norm() / v(p.curvature(u));
    }
    t += sum / (3.0 * n);
  }
  return t;
}

TEST(TimedPath, StraightLineRunsAtVMax) {
  const G2cbsSmoother smoother(SmoothingOptions{});
  const SmoothedPath line = smoother.smooth({V(0, 0, 1), V(10, 0, 1)});
  const TimedPath tp(line, speed());
  EXPECT_NEAR(tp.length(), 10.0, 1e-12);
  EXPECT_NEAR(tp.duration(), 2.0, 1e-12);
  EXPECT_LT((tp.positionAt(1.0) - V(5, 0, 1)).norm(), 1e-9);
  EXPECT_LT((tp.velocityAt(1.0) - V(5, 0, 0)).norm(), 1e-9);
  EXPECT_LT((tp.positionAt(tp.duration()) - V(10, 0, 1)).norm(), 1e-12);
  EXPECT_LT((tp.positionAt(100.0) - V(10, 0, 1)).norm(), 1e-12);  // clamped
  EXPECT_LT((tp.positionAt(-1.0) - V(0, 0, 1)).norm(), 1e-12);
  for (const auto& s : tp.samples()) EXPECT_DOUBLE_EQ(s.v_mps, 5.0);
}

TEST(TimedPath, SlowerOnCurvesNeverAboveVMax) {
  const SpeedOptions sp = speed();
  const TimedPath tp(hallwayPath(), sp);
  double v_lowest = sp.v_max_mps;
  for (const auto& s : tp.samples()) {
    EXPECT_LE(s.v_mps, sp.v_max_mps);
    EXPECT_GE(s.v_mps, sp.v_min_mps);
    EXPECT_NEAR(s.v_mps, std::max(sp.v_min_mps, sp.v_max_mps - sp.curvature_gain * s.kappa), 1e-12);
    v_lowest = std::min(v_lowest, s.v_mps);
    if (s.kappa == 0.0) {
      EXPECT_DOUBLE_EQ(s.v_mps, sp.v_max_mps);
    }
  }
  // At κ_max = 2 and m = 1 the corners slow the path to ~3 m/s.
  EXPECT_NEAR(v_lowest, sp.v_max_mps - sp.curvature_gain * tp.path().maxCurvature(), 0.02);
  EXPECT_LT(v_lowest, 3.05);
}

TEST(TimedPath, TimeIsMonotonicAndMatchesTheIntegral) {
  const SpeedOptions sp = speed();
  const SmoothedPath path = hallwayPath();
  const TimedPath tp(path, sp);
  const auto& smp = tp.samples();
  ASSERT_GT(smp.size(), 100U);
  EXPECT_DOUBLE_EQ(smp.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(smp.front().s_m, 0.0);
  const double kappa_max = path.maxCurvature();
  double max_dv = 0.0;  // largest speed change between neighbouring samples
  for (std::size_t i = 1; i < smp.size(); ++i) {
    ASSERT_GT(smp[i].t_s, smp[i - 1].t_s);
    const double ds = smp[i].s_m - smp[i - 1].s_m;
    ASSERT_GT(ds, 0.0);
    ASSERT_LE(ds, sp.sample_ds_m + 1e-12);  // fine arc-length sampling
    // Sample spacing in s is arc length: chord = arc − κ² ds³ / 24 + ...
    const double chord = (smp[i].p_W - smp[i - 1].p_W).norm();
    EXPECT_LE(chord, ds + 1e-12);
    EXPECT_GE(chord, ds - kappa_max * kappa_max * ds * ds * ds / 24.0 - 1e-10);
    max_dv = std::max(max_dv, std::abs(smp[i].v_mps - smp[i - 1].v_mps));
  }
  EXPECT_NEAR(tp.length(), path.length(), 1e-9);
  // Trapezoidal t(s) on 2 cm samples: second-order accurate.
  const double reference = referenceDuration(path, sp);
  const double err_2cm = std::abs(tp.duration() - reference);
  EXPECT_LT(err_2cm, 1e-4 * reference);
  SpeedOptions finer = sp;
  finer.sample_ds_m = 0.005;
  const double err_5mm = std::abs(TimedPath(path, finer).duration() - reference);
  EXPECT_LT(err_5mm, err_2cm / 8.0);  // ~16x for a 4x finer step
  // Positions by time move at the parametrised speed.
  for (double t = 0.05; t < tp.duration() - 0.05; t += 0.173) {
    const double dt = 1e-4;
    const double moved = (tp.positionAt(t + dt) - tp.positionAt(t - dt)).norm() / (2 * dt);
    // s(t) is linear between samples, so the rate of positionAt(t) may differ from the exact
    // v(κ) by at most the speed change across one sample interval.
    EXPECT_NEAR(moved, tp.speedAt(t), max_dv + 1e-3) << "t " << t;
    EXPECT_NEAR(tp.velocityAt(t).norm(), tp.speedAt(t), 1e-12);
    EXPECT_GT(tp.velocityAt(t).normalized().dot((tp.positionAt(t + dt) - tp.positionAt(t - dt)).normalized()),
              1.0 - 1e-6);
    EXPECT_NEAR(tp.tAt(tp.sAt(t)), t, 1e-9);
  }
}

TEST(TimedPath, EndsAtThePathEnd) {
  const SmoothedPath path = hallwayPath();
  const TimedPath tp(path, speed());
  EXPECT_LT((tp.positionAt(tp.duration()) - V(2, 9, 1.2)).norm(), 1e-12);
  EXPECT_LT((tp.positionAt(0.0) - V(0, 0, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(tp.sAt(tp.duration()), tp.length(), 1e-12);
  EXPECT_GT(tp.velocityAt(0.0).normalized().dot(V::UnitX()), 1.0 - 1e-12);
  EXPECT_GT(tp.velocityAt(tp.duration()).normalized().dot((V(2, 9, 1.2) - V(8, 6, 1.8)).normalized()), 1.0 - 1e-12);
}

TEST(TimedPath, SpeedFloorHoldsOnTightTurns) {
  const SpeedOptions sp = speed(5.0, 2.5, 10.0);  // 5 - 10 κ would go negative at κ = 2
  const TimedPath tp(hallwayPath(), sp);
  int floored = 0;
  for (const auto& s : tp.samples()) {
    EXPECT_GE(s.v_mps, 2.5);
    floored += s.v_mps == 2.5 ? 1 : 0;
  }
  EXPECT_GT(floored, 0);
  EXPECT_TRUE(std::isfinite(tp.duration()));
}

TEST(TimedPath, CurvatureSamplesAreExact) {
  const SmoothedPath path = hallwayPath();
  const TimedPath tp(path, speed());
  for (const auto& s : tp.samples()) {
    const PathPiece& p = path.pieces()[static_cast<std::size_t>(s.piece)];
    EXPECT_DOUBLE_EQ(s.kappa, p.curvature(s.u));
    EXPECT_LT((s.p_W - p.position(s.u)).norm(), 1e-15);
  }
  EXPECT_NEAR(tp.curvatureAt(tp.tAt(1.0)), 0.0, 1e-12);  // still on the first line
}

TEST(TimedPath, PointPathHasZeroDuration) {
  const G2cbsSmoother smoother(SmoothingOptions{});
  const TimedPath tp(smoother.smooth({V(1, 2, 3)}), speed());
  EXPECT_DOUBLE_EQ(tp.duration(), 0.0);
  EXPECT_DOUBLE_EQ(tp.length(), 0.0);
  EXPECT_EQ(tp.positionAt(0.5), V(1, 2, 3));
  EXPECT_EQ(tp.velocityAt(0.5), V::Zero());
}

TEST(TimedPath, MinClearanceIsTheSmallestSampleDistance) {
  // 10 m × 10 m free box with the map edge as wall; a path hugging x = 1.
  const mapping::OccupancyGrid2D grid(100, 100, 0.1, Eigen::Vector2d::Zero(), mapping::CellState::kFree);
  const mapping::DistanceField2D field(grid, mapping::UnknownPolicy::kFree);
  const G2cbsSmoother smoother(SmoothingOptions{});
  const TimedPath tp(smoother.smooth({V(1, 3, 1.5), V(1, 7, 1.5)}), speed());  // 1 m from the left edge
  EXPECT_NEAR(tp.minClearance(field), 1.0, 1e-6);  // the field stores floats
}

/// The cold-start guide: on the path up to the horizon time, then straight to an off-path
/// point. A horizon time whose last knot time t N / N rounds above t once gave a 0/0 knot
/// (NaN) with no off-path part (docs/results.md, failure analyses of the hallway cells).
TEST(GuidePositions, FollowThePathThenGoStraightAndStayFiniteWhenTheKnotTimeRoundsUp) {
  const TimedPath tp(hallwayPath(), speed());
  constexpr int kN = 10;
  double t = 0.0;
  for (int i = 1; i < 100000 && t == 0.0; ++i) {
    const double c = 0.2 + 1e-5 * i;
    if (c * kN / kN > c) t = c;
  }
  ASSERT_GT(t, 0.0) << "no horizon time found whose last knot time rounds up";
  ASSERT_LT(t, tp.duration());

  const std::vector<V> on_path = guidePositions(tp, t, tp.positionAt(t), 0.0, kN);
  ASSERT_EQ(on_path.size(), static_cast<std::size_t>(kN) + 1);
  for (int k = 0; k <= kN; ++k) {
    ASSERT_TRUE(on_path[static_cast<std::size_t>(k)].allFinite()) << "knot " << k;
    EXPECT_LT((on_path[static_cast<std::size_t>(k)] - tp.positionAt(t * k / kN)).norm(), 1e-9) << "knot " << k;
  }

  // Off the path: half the time on it, half on a straight line to the point 1 m to the side.
  const V side = tp.positionAt(t) + V(0, 1, 0);
  const std::vector<V> off = guidePositions(tp, t, side, t, kN);
  for (int k = 0; k <= kN / 2; ++k) {
    EXPECT_LT((off[static_cast<std::size_t>(k)] - tp.positionAt(2.0 * t * k / kN)).norm(), 1e-9) << "knot " << k;
  }
  EXPECT_LT((off.back() - side).norm(), 1e-9);
  EXPECT_LT((off[kN / 2 + 2] - (tp.positionAt(t) + V(0, 0.4, 0))).norm(), 1e-9);
}

}  // namespace
}  // namespace aerobat::planning
