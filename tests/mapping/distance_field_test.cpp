#include "aerobat/mapping/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "aerobat/mapping/map_snapshot.hpp"

namespace aerobat::mapping {
namespace {

constexpr double kRes = 0.1;
// The field stores float (µm precision), so "exact" comparisons use 1e-6 m.

/// Distance from p to the axis-aligned box [lo, hi] (0 inside).
double boxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const Eigen::Vector2d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.norm();
}

/// Analytic signed distance to the union of obstacle cells and the outside of the grid
/// (brute force over cells), the reference the field is checked against.
double analyticSignedDistance(const OccupancyGrid2D& grid, const Eigen::Vector2d& p, bool unknown_is_obstacle) {
  const auto obstacle = [&](int c, int r) {
    const CellState s = grid.at(c, r);
    return s == CellState::kOccupied || (unknown_is_obstacle && s == CellState::kUnknown);
  };
  const Eigen::Vector2d lo = grid.minCorner();
  const Eigen::Vector2d hi = grid.maxCorner();
  const CellIndex here = grid.worldToCell(p);
  const bool inside_obstacle = obstacle(here.col, here.row);
  double best = std::numeric_limits<double>::infinity();
  if (!inside_obstacle) {
    // Distance to the outside of the grid.
    best = std::min({p.x() - lo.x(), hi.x() - p.x(), p.y() - lo.y(), hi.y() - p.y()});
  }
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      if (obstacle(c, r) == inside_obstacle) continue;
      const Eigen::Vector2d clo = grid.minCorner() + grid.resolution() * Eigen::Vector2d(c, r);
      best = std::min(best, boxDistance(p, clo, clo + Eigen::Vector2d::Constant(grid.resolution())));
    }
  }
  return inside_obstacle ? -best : best;
}

/// 40 × 30 cells, a solid block and a wall stub; everything else free.
OccupancyGrid2D makeGrid() {
  OccupancyGrid2D grid(40, 30, kRes, Eigen::Vector2d(-1.0, 2.0), CellState::kFree);
  for (int r = 10; r < 18; ++r) {
    for (int c = 12; c < 22; ++c) grid.set(c, r, CellState::kOccupied);
  }
  for (int r = 0; r < 6; ++r) grid.set(30, r, CellState::kOccupied);
  return grid;
}

TEST(DistanceField2D, CellCentresMatchAnalyticDistance) {
  const OccupancyGrid2D grid = makeGrid();
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  double worst = 0.0;
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      const double expected = analyticSignedDistance(grid, p, false);
      const double got = field.distance(p);
      worst = std::max(worst, std::abs(got - expected));
      ASSERT_NEAR(got, expected, 0.5 * kRes) << "cell " << c << "," << r;
      ASSERT_NEAR(got, field.cellValue(c, r), 1e-12);  // the interpolant passes through the centres
    }
  }
  EXPECT_LT(worst, 0.25 * kRes);  // (sqrt(2) - 1) / 2 cells is the convention's worst case
}

TEST(DistanceField2D, WallFaceDistanceIsExactAlongAxis) {
  const OccupancyGrid2D grid = makeGrid();
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  // The block's left face is x = -1 + 12 * 0.1 = 0.2; row 14 is mid-block.
  for (int c = 8; c < 12; ++c) {  // closer to the block than to the map edge
    const Eigen::Vector2d p = grid.cellCenter(c, 14);
    EXPECT_NEAR(field.distance(p), 0.2 - p.x(), 1e-6);
  }
}

TEST(DistanceField2D, NegativeInsideObstaclesAndZeroOnBoundary) {
  const OccupancyGrid2D grid = makeGrid();
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  EXPECT_LT(field.distance(grid.cellCenter(16, 13)), -0.25);  // deep inside the block
  EXPECT_NEAR(field.distance(grid.cellCenter(16, 13)), -0.35, 1e-6);  // 4 cells from its top face
  for (int r = 10; r < 18; ++r) {
    for (int c = 12; c < 22; ++c) EXPECT_LT(field.distance(grid.cellCenter(c, r)), 0.0);
  }
  // Between a free and an occupied cell centre the field crosses zero at the face.
  EXPECT_NEAR(field.distance({0.2, grid.cellCenter(0, 14).y()}), 0.0, 1e-6);
}

TEST(DistanceField2D, GradientPointsAwayFromWalls) {
  const OccupancyGrid2D grid = makeGrid();
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  // Left of the block: away = -x. Above it: away = +y. Right of the stub: +x.
  struct Probe {
    Eigen::Vector2d p;
    Eigen::Vector2d away;
  };
  const Probe probes[] = {{{0.05, 3.4}, {-1.0, 0.0}},
                          {{0.7, 3.92}, {0.0, 1.0}},
                          {{2.2, 2.25}, {1.0, 0.0}},
                          {{1.4, 2.8}, {std::sqrt(0.5), -std::sqrt(0.5)}}};  // off the block's corner
  for (const auto& pr : probes) {
    Eigen::Vector2d g;
    const double d = field.distanceAndGradient(pr.p, &g);
    EXPECT_GT(d, 0.0);
    EXPECT_GT(g.dot(pr.away), 0.9) << pr.p.transpose() << " grad " << g.transpose();
    EXPECT_NEAR(g.norm(), 1.0, 0.15);
  }
}

TEST(DistanceField2D, JetEvaluationMatchesFiniteDifferences) {
  const OccupancyGrid2D grid = makeGrid();
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  using Jet = ceres::Jet<double, 2>;
  constexpr double h = 1e-6;
  const Eigen::Vector2d points[] = {{0.03, 2.51}, {0.77, 3.13}, {1.234, 3.777}, {-0.5, 4.6}, {2.61, 2.05},
                                    {0.5, 3.4},   {-1.2, 3.0},  {3.4, 5.3}};  // last two: outside the grid
  for (const auto& p : points) {
    Jet d;
    field.evaluate(Jet(p.x(), 0), Jet(p.y(), 1), &d);
    EXPECT_DOUBLE_EQ(d.a, field.distance(p));
    const double fdx = (field.distance(p.x() + h, p.y()) - field.distance(p.x() - h, p.y())) / (2 * h);
    const double fdy = (field.distance(p.x(), p.y() + h) - field.distance(p.x(), p.y() - h)) / (2 * h);
    EXPECT_NEAR(d.v[0], fdx, 1e-5) << p.transpose();
    EXPECT_NEAR(d.v[1], fdy, 1e-5) << p.transpose();
  }
}

TEST(DistanceField2D, OutsideTheGridIsOccupied) {
  const OccupancyGrid2D grid = makeGrid();
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  // Free border cell: half a cell from the edge-wall.
  EXPECT_NEAR(field.distance(grid.cellCenter(0, 25)), 0.5 * kRes, 1e-6);
  EXPECT_LT(field.distance({-1.05, 4.5}), 0.0);
  const double near = field.distance({-1.5, 4.5});
  const double far = field.distance({-3.0, 4.5});
  EXPECT_LT(near, 0.0);
  EXPECT_NEAR(far - near, -1.5, 1e-6);  // beyond the padding it falls 1 m per m
  EXPECT_LT(field.distance({100.0, -100.0}), -100.0);
  EXPECT_TRUE(std::isnan(field.distance(std::nan(""), 3.0)));
  EXPECT_FALSE(field.distance(std::nan(""), 3.0) >= 0.0);
}

TEST(DistanceField2D, UnknownPolicyDecidesWhetherUnseenSpaceBlocks) {
  // Free left half, unknown right half (x >= 1.0), no walls except the map edge.
  OccupancyGrid2D grid(40, 20, kRes, Eigen::Vector2d::Zero(), CellState::kFree);
  for (int r = 0; r < 20; ++r) {
    for (int c = 10; c < 40; ++c) grid.set(c, r, CellState::kUnknown);
  }
  const DistanceField2D optimistic(grid, UnknownPolicy::kFree);
  const DistanceField2D cautious(grid, UnknownPolicy::kOccupied);
  EXPECT_EQ(optimistic.unknownPolicy(), UnknownPolicy::kFree);
  EXPECT_EQ(cautious.unknownPolicy(), UnknownPolicy::kOccupied);

  const Eigen::Vector2d in_known = grid.cellCenter(7, 10);  // x = 0.75, 0.25 m from unknown
  EXPECT_NEAR(cautious.distance(in_known), 0.25, 1e-6);
  EXPECT_NEAR(optimistic.distance(in_known), 0.75, 1e-6);  // nearest wall: the map's left edge
  const Eigen::Vector2d in_unknown = grid.cellCenter(25, 10);
  EXPECT_GT(optimistic.distance(in_unknown), 0.9);
  EXPECT_LT(cautious.distance(in_unknown), -1.0);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      ASSERT_NEAR(cautious.distance(p), analyticSignedDistance(grid, p, true), 0.5 * kRes);
      ASSERT_NEAR(optimistic.distance(p), analyticSignedDistance(grid, p, false), 0.5 * kRes);
    }
  }
}

TEST(DistanceField2D, AllOccupiedGridIsNegativeEverywhere) {
  const OccupancyGrid2D grid(5, 5, 1.0, Eigen::Vector2d::Zero(), CellState::kOccupied);
  const DistanceField2D field(grid, UnknownPolicy::kFree);
  EXPECT_LT(field.distance({2.5, 2.5}), 0.0);
  EXPECT_TRUE(std::isfinite(field.distance({2.5, 2.5})));
  EXPECT_LT(field.maxDistance(), 0.0);
}

TEST(MapSnapshot, BundlesGridFieldAndStamp) {
  OccupancyGrid2D grid = makeGrid();
  const auto snap = MapSnapshot::build(std::move(grid), UnknownPolicy::kOccupied, 123456789, 7);
  ASSERT_NE(snap, nullptr);
  EXPECT_EQ(snap->tSampleNs(), 123456789);
  EXPECT_EQ(snap->seq(), 7U);
  EXPECT_EQ(snap->grid().width(), 40);
  EXPECT_EQ(snap->distanceField().width(), 40);
  EXPECT_EQ(snap->distanceField().unknownPolicy(), UnknownPolicy::kOccupied);
  EXPECT_NEAR(snap->distanceField().distance(snap->grid().cellCenter(9, 14)), 0.2 - snap->grid().cellCenter(9, 14).x(),
              1e-6);
  EXPECT_THROW((void)MapSnapshot::build(OccupancyGrid2D(), UnknownPolicy::kFree, 0, 0), std::invalid_argument);
}

TEST(MapSnapshot, AFieldBuiltOnFirstUseIsTheSameBitForBitAndBuiltOnce) {
  const auto now = MapSnapshot::build(makeGrid(), UnknownPolicy::kFree, 1, 1, FieldBuild::kNow);
  const auto lazy = MapSnapshot::build(makeGrid(), UnknownPolicy::kFree, 1, 1, FieldBuild::kOnFirstUse);
  EXPECT_EQ(lazy->unknownPolicy(), UnknownPolicy::kFree);
  // Two threads ask at once: one build, one object.
  const DistanceField2D* seen[2] = {nullptr, nullptr};
  std::thread a([&] { seen[0] = &lazy->distanceField(); });
  std::thread b([&] { seen[1] = &lazy->distanceField(); });
  a.join();
  b.join();
  EXPECT_EQ(seen[0], seen[1]);
  EXPECT_EQ(seen[0], &lazy->distanceField());
  const DistanceField2D& f = now->distanceField();
  const DistanceField2D& g = lazy->distanceField();
  ASSERT_EQ(f.width(), g.width());
  ASSERT_EQ(f.height(), g.height());
  for (int r = -DistanceField2D::kPadCells; r < f.height() + DistanceField2D::kPadCells; ++r) {
    for (int c = -DistanceField2D::kPadCells; c < f.width() + DistanceField2D::kPadCells; ++c) {
      ASSERT_EQ(f.cellValue(c, r), g.cellValue(c, r)) << c << ", " << r;
    }
  }
  EXPECT_THROW((void)MapSnapshot::build(OccupancyGrid2D(), UnknownPolicy::kFree, 0, 0, FieldBuild::kOnFirstUse),
               std::invalid_argument);
}

}  // namespace
}  // namespace aerobat::mapping
