#include "aerobat/mapping/frontier_search.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace aerobat::mapping {
namespace {

constexpr double kRes = 0.1;

/// A grid drawn as text, top row first: '.' free, '#' occupied, '?' unknown, 'V' the
/// vehicle (a free cell). Origin at (0, 0).
struct Drawn {
  OccupancyGrid2D grid;
  Eigen::Vector2d vehicle_W = Eigen::Vector2d::Zero();
};

Drawn draw(const std::vector<std::string>& rows) {
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows.front().size());
  std::vector<CellState> cells;
  Drawn d;
  for (int r = 0; r < h; ++r) {
    EXPECT_EQ(static_cast<int>(rows[static_cast<std::size_t>(r)].size()), w);
    for (int c = 0; c < w; ++c) {
      const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      cells.push_back(ch == '#' ? CellState::kOccupied : ch == '?' ? CellState::kUnknown : CellState::kFree);
      if (ch == 'V') d.vehicle_W = kRes * Eigen::Vector2d(c + 0.5, (h - 1 - r) + 0.5);
    }
  }
  d.grid = OccupancyGrid2D::fromCells(w, h, kRes, Eigen::Vector2d::Zero(), cells, RowOrder::kTopDown);
  return d;
}

/// Cell (col, row-from-top) of a drawing of height h, as a CellIndex (row 0 = bottom).
CellIndex at(int col, int row_from_top, int h) { return {col, h - 1 - row_from_top}; }

std::vector<CellIndex> sorted(std::vector<CellIndex> v) {
  std::sort(v.begin(), v.end(), [](const CellIndex& a, const CellIndex& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  return v;
}

TEST(FrontierSearch, CorridorEndingInUnknownHasOneFrontierAtItsEnd) {
  const Drawn d = draw({
      "##########",
      "#V....????",
      "#.....????",
      "#.....????",
      "##########",
  });
  FrontierSearch search({.min_cells = 2});
  const FrontierSet f = search.find(d.grid, d.vehicle_W);
  ASSERT_EQ(f.groups.size(), 1U);
  const FrontierGroup& g = f.groups[0];
  EXPECT_EQ(sorted(g.cells), sorted({at(5, 1, 5), at(5, 2, 5), at(5, 3, 5)}));
  EXPECT_EQ(g.size(), 3U);
  EXPECT_NEAR(g.mean_W.x(), 0.55, 1e-12);  // column 5's centre
  EXPECT_NEAR(g.mean_W.y(), 0.25, 1e-12);  // middle row's centre
  EXPECT_EQ(g.nearest_to_mean, at(5, 2, 5));
  EXPECT_EQ(f.groupAt(at(5, 2, 5)), 0);
  EXPECT_EQ(f.groupAt(at(4, 2, 5)), FrontierSet::kNoGroup);
  EXPECT_EQ(f.visited_cells, 15U);
  ASSERT_TRUE(f.start.has_value());
}

TEST(FrontierSearch, SeparateUnknownRegionsGiveSeparateGroups) {
  const Drawn d = draw({
      "#??#######",
      "#........#",
      "#...V....?",
      "#........?",
      "#........?",
      "##########",
  });
  const FrontierSet f = FrontierSearch({.min_cells = 2}).find(d.grid, d.vehicle_W);
  ASSERT_EQ(f.groups.size(), 2U);
  std::vector<std::size_t> sizes = {f.groups[0].size(), f.groups[1].size()};
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{2, 3}));  // the two cells under the top gap, three left of the right one
}

TEST(FrontierSearch, TouchingFrontierCellsMergeIntoOneGroup) {
  // An L-shaped unknown region around a corner: its frontier runs down one side and along the
  // bottom, and the two legs found separately by the fill join at the corner cell.
  const Drawn d = draw({
      "#######",
      "#V...?#",
      "#....?#",
      "#....?#",
      "#?????#",
      "#######",
  });
  const FrontierSet f = FrontierSearch({.min_cells = 2}).find(d.grid, d.vehicle_W);
  ASSERT_EQ(f.groups.size(), 1U);
  // Right column (col 4, rows 1-3) and bottom row (row 3, cols 1-4): 3 + 4 - 1 shared = 6 cells.
  EXPECT_EQ(f.groups[0].size(), 6U);

  // Frontier cells that only touch corner to corner along a diagonal unknown line are one
  // group (8-connected grouping); the region beyond the diagonal is not reached (4-connected fill).
  const Drawn diag = draw({
      "#####?",
      "#V..?#",
      "#..?.#",
      "#.?..#",
      "#?...#",
      "######",
  });
  const FrontierSet fd = FrontierSearch({.min_cells = 2}).find(diag.grid, diag.vehicle_W);
  ASSERT_EQ(fd.groups.size(), 1U);
  EXPECT_EQ(sorted(fd.groups[0].cells), sorted({at(3, 1, 6), at(2, 2, 6), at(1, 3, 6)}));
  EXPECT_EQ(fd.visited_cells, 6U);
}

TEST(FrontierSearch, SmallGroupsAreDropped) {
  // A one-cell sensing gap in the middle of known space: its four free neighbours are one
  // group of 4 cells (8-connected around the hole).
  const Drawn d = draw({
      "#######",
      "#V....#",
      "#..?..#",
      "#.....#",
      "#######",
  });
  EXPECT_EQ(FrontierSearch({.min_cells = 5}).find(d.grid, d.vehicle_W).groups.size(), 0U);
  const FrontierSet kept = FrontierSearch({.min_cells = 4}).find(d.grid, d.vehicle_W);
  ASSERT_EQ(kept.groups.size(), 1U);
  EXPECT_EQ(kept.groups[0].size(), 4U);
  EXPECT_NEAR((kept.groups[0].mean_W - Eigen::Vector2d(0.35, 0.25)).norm(), 0.0, 1e-12);  // the hole's centre
  // The dropped group's cells carry no label.
  const FrontierSet dropped = FrontierSearch({.min_cells = 5}).find(d.grid, d.vehicle_W);
  EXPECT_EQ(dropped.groupAt(at(3, 1, 5)), FrontierSet::kNoGroup);
}

TEST(FrontierSearch, NothingWhenEverythingIsKnown) {
  const Drawn d = draw({
      "########",
      "#V.....#",
      "#...#..#",
      "#......#",
      "########",
  });
  const FrontierSet f = FrontierSearch({.min_cells = 1}).find(d.grid, d.vehicle_W);
  EXPECT_TRUE(f.empty());
  EXPECT_EQ(f.visited_cells, 17U);
  // The map edge is a wall, not a frontier.
  OccupancyGrid2D open(20, 10, kRes, Eigen::Vector2d::Zero(), CellState::kFree);
  EXPECT_TRUE(FrontierSearch({.min_cells = 1}).find(open, {1.0, 0.5}).empty());
}

TEST(FrontierSearch, FillStaysInTheVehiclesConnectedFreeRegion) {
  // Two rooms separated by a wall; only the right one touches unknown space. A diagonal gap
  // in the wall does not connect them (4-connected fill).
  const Drawn d = draw({
      "###########",
      "#V..#.....?",
      "#...#.....?",
      "#..#......?",
      "###########",
  });
  FrontierSearch search({.min_cells = 1});
  const FrontierSet left = search.find(d.grid, d.vehicle_W);
  EXPECT_TRUE(left.empty());
  EXPECT_EQ(left.visited_cells, 8U);
  const FrontierSet right = search.find(d.grid, {0.75, 0.25});  // col 7, a free cell of the right room
  ASSERT_EQ(right.groups.size(), 1U);
  EXPECT_EQ(right.groups[0].size(), 3U);
}

TEST(FrontierSearch, StartsFromTheNearestFreeCellWhenTheVehicleCellIsNot) {
  const Drawn d = draw({
      "#########",
      "#???....?",
      "#???....?",
      "#???....?",
      "#########",
  });
  // The vehicle sits in unknown space 0.2 m left of the first free column.
  const Eigen::Vector2d p(0.25, 0.25);
  const FrontierSet near = FrontierSearch({.min_cells = 1, .start_search_radius_m = 0.3}).find(d.grid, p);
  ASSERT_TRUE(near.start.has_value());
  EXPECT_EQ(near.start->col, 4);
  EXPECT_EQ(near.groups.size(), 2U);  // left (towards the unknown block) and right ends
  const FrontierSet none = FrontierSearch({.min_cells = 1, .start_search_radius_m = 0.1}).find(d.grid, p);
  EXPECT_FALSE(none.start.has_value());
  EXPECT_TRUE(none.empty());
}

TEST(FrontierSearch, ReusesItsBuffersAcrossGridSizes) {
  FrontierSearch search({.min_cells = 1});
  const Drawn small = draw({"#####", "#V.?#", "#####"});
  EXPECT_EQ(search.find(small.grid, small.vehicle_W).groups.size(), 1U);
  OccupancyGrid2D big(600, 400, kRes, Eigen::Vector2d::Zero(), CellState::kFree);
  for (int r = 0; r < 400; ++r) big.set(599, r, CellState::kUnknown);
  const FrontierSet f = search.find(big, {1.0, 1.0});
  ASSERT_EQ(f.groups.size(), 1U);
  EXPECT_EQ(f.groups[0].size(), 400U);
  EXPECT_EQ(f.visited_cells, 599U * 400U);
  EXPECT_EQ(search.find(small.grid, small.vehicle_W).groups.size(), 1U);
}

}  // namespace
}  // namespace aerobat::mapping
