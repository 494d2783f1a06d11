#include "aerobat/planning/sensing_gap.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "aerobat/mapping/frontier_search.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;

/// 20 m × 20 m at 0.1 m: a 4 m corridor along +y (x ∈ [14, 18], from y = 2), rock round it.
/// Seen up to y = 8.4 (unknown beyond, walls included), and a shadow of the sensor's wedge
/// along the left wall (x < 15, y > 6.5: unknown) — a stale stereo map at a corridor's start.
OccupancyGrid2D staleCorridor() {
  OccupancyGrid2D grid(200, 200, 0.1, Eigen::Vector2d::Zero(), CellState::kOccupied);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      if (p.y() > 8.4 || (p.x() < 15.0 && p.x() > 13.0 && p.y() > 6.5)) {
        grid.set(c, r, CellState::kUnknown);
      } else if (p.x() > 14.0 && p.x() < 18.0 && p.y() > 2.0) {
        grid.set(c, r, CellState::kFree);
      }
    }
  }
  return grid;
}

/// A 10 m × 10 m room, free inside, rock round it.
OccupancyGrid2D room() {
  OccupancyGrid2D grid(140, 140, 0.1, Eigen::Vector2d::Zero(), CellState::kOccupied);
  for (int r = 20; r < 120; ++r) {
    for (int c = 20; c < 120; ++c) grid.set(c, r, CellState::kFree);
  }
  return grid;
}

TEST(SensingGap, TheStaleFrontierOpensUpTheCorridorLeaningIntoTheShadow) {
  const OccupancyGrid2D grid = staleCorridor();
  const mapping::FrontierSet frontiers = mapping::FrontierSearch().find(grid, {16.0, 4.0});
  ASSERT_FALSE(frontiers.empty());
  const auto opening = frontierOpening(grid, frontiers, {16.0, 8.2}, 1.5);
  ASSERT_TRUE(opening);
  EXPECT_NEAR(opening->normal.norm(), 1.0, 1e-12);
  EXPECT_GT(opening->normal.y(), 0.8) << "into the unknown ahead";
  EXPECT_LT(opening->normal.x(), -0.05) << "and towards the wedge's shadow on the left";
  EXPECT_GT(opening->middle_W.y(), 6.0);
  EXPECT_FALSE(frontierOpening(grid, frontiers, {16.0, 3.0}, 1.5)) << "no frontier within 1.5 m";
}

TEST(SensingGap, TheCorridorAxisRunsAlongTheWallsAndTheWayOnTakesIt) {
  const OccupancyGrid2D grid = staleCorridor();
  const mapping::DistanceField2D field(grid, mapping::UnknownPolicy::kFree);
  const mapping::FrontierSet frontiers = mapping::FrontierSearch().find(grid, {16.0, 4.0});
  const auto opening = frontierOpening(grid, frontiers, {16.0, 8.2}, 1.5);
  ASSERT_TRUE(opening);
  const auto axis = corridorAxis(grid, field, opening->middle_W, 3.0);
  ASSERT_TRUE(axis);
  EXPECT_GT(std::abs(axis->y()), 0.99) << axis->transpose();
  const Eigen::Vector2d way = wayOn(*opening, axis);
  EXPECT_GT(way.y(), 0.99) << "signed along the frontier's normal: " << way.transpose();
  // An axis across the opening's normal is not the way on: the normal is.
  EXPECT_EQ(wayOn(*opening, Eigen::Vector2d(1.0, 0.0)), opening->normal);
  EXPECT_EQ(wayOn(*opening, std::nullopt), opening->normal);
}

TEST(SensingGap, ARoomHasNoCorridorAxis) {
  const OccupancyGrid2D grid = room();
  const mapping::DistanceField2D field(grid, mapping::UnknownPolicy::kFree);
  EXPECT_FALSE(corridorAxis(grid, field, {7.0, 7.0}, 3.0)) << "the walls all round: no one axis";
  EXPECT_FALSE(corridorAxis(grid, field, {0.5, 0.5}, 0.5)) << "in rock: no free cells";
}

}  // namespace
}  // namespace aerobat::planning
