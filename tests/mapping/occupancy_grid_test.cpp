#include "aerobat/mapping/occupancy_grid.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace aerobat::mapping {
namespace {

TEST(OccupancyGrid2D, WorldToCellUsesOriginCornerAndBottomRow) {
  const OccupancyGrid2D grid(10, 5, 0.2, Eigen::Vector2d(-1.0, 3.0), CellState::kFree);
  EXPECT_EQ(grid.worldToCell({-1.0, 3.0}), (CellIndex{0, 0}));
  EXPECT_EQ(grid.worldToCell({-0.99, 3.01}), (CellIndex{0, 0}));
  EXPECT_EQ(grid.worldToCell({-0.81, 3.39}), (CellIndex{0, 1}));
  EXPECT_EQ(grid.worldToCell({0.99, 3.99}), (CellIndex{9, 4}));
  EXPECT_EQ(grid.worldToCell({-1.01, 2.99}), (CellIndex{-1, -1}));
  EXPECT_FALSE(grid.worldToCellChecked({1.0, 3.5}).has_value());  // x = max corner: outside
  EXPECT_TRUE(grid.worldToCellChecked({0.999, 3.5}).has_value());

  const Eigen::Vector2d c = grid.cellCenter(3, 2);
  EXPECT_DOUBLE_EQ(c.x(), -1.0 + 3.5 * 0.2);
  EXPECT_DOUBLE_EQ(c.y(), 3.0 + 2.5 * 0.2);
  EXPECT_EQ(grid.worldToCell(c), (CellIndex{3, 2}));
  EXPECT_TRUE(grid.maxCorner().isApprox(Eigen::Vector2d(1.0, 4.0)));
}

TEST(OccupancyGrid2D, NonFiniteWorldPointIsOutside) {
  const OccupancyGrid2D grid(4, 4, 1.0, Eigen::Vector2d::Zero(), CellState::kFree);
  EXPECT_FALSE(grid.worldToCellChecked({std::nan(""), 1.0}).has_value());
  EXPECT_FALSE(grid.worldToCellChecked({1e300, 1.0}).has_value());
}

TEST(OccupancyGrid2D, FromOccupancyBottomUpAndTopDown) {
  // 3 wide, 2 high; only the first buffer entry is occupied.
  const std::vector<std::uint8_t> flags = {1, 0, 0, 0, 0, 0};
  const auto bottom_up = OccupancyGrid2D::fromOccupancy(3, 2, 0.5, Eigen::Vector2d::Zero(), flags);
  EXPECT_EQ(bottom_up.at(0, 0), CellState::kOccupied);
  EXPECT_EQ(bottom_up.at(0, 1), CellState::kFree);
  const auto top_down =
      OccupancyGrid2D::fromOccupancy(3, 2, 0.5, Eigen::Vector2d::Zero(), flags, RowOrder::kTopDown);
  EXPECT_EQ(top_down.at(0, 1), CellState::kOccupied);  // image row 0 is the top row
  EXPECT_EQ(top_down.at(0, 0), CellState::kFree);
  EXPECT_EQ(top_down.count(CellState::kOccupied), 1U);
  EXPECT_EQ(top_down.count(CellState::kFree), 5U);
  EXPECT_EQ(top_down.count(CellState::kUnknown), 0U);
}

TEST(OccupancyGrid2D, FromCellsKeepsThreeStates) {
  const std::vector<CellState> cells = {CellState::kUnknown, CellState::kFree, CellState::kOccupied,
                                        CellState::kFree};
  const auto grid = OccupancyGrid2D::fromCells(2, 2, 1.0, Eigen::Vector2d::Zero(), cells);
  EXPECT_EQ(grid.at(0, 0), CellState::kUnknown);
  EXPECT_EQ(grid.at(1, 0), CellState::kFree);
  EXPECT_EQ(grid.at(0, 1), CellState::kOccupied);
  const std::vector<CellState> bad = {CellState::kFree, static_cast<CellState>(7), CellState::kFree,
                                      CellState::kFree};
  EXPECT_THROW((void)OccupancyGrid2D::fromCells(2, 2, 1.0, Eigen::Vector2d::Zero(), bad), std::invalid_argument);
}

TEST(OccupancyGrid2D, RejectsBadShapeAndBuffer) {
  EXPECT_THROW(OccupancyGrid2D(0, 3, 0.1, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid2D(3, 3, 0.0, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid2D(3, 3, -0.1, Eigen::Vector2d::Zero()), std::invalid_argument);
  const std::vector<std::uint8_t> flags(5, 0);
  EXPECT_THROW((void)OccupancyGrid2D::fromOccupancy(3, 2, 0.1, Eigen::Vector2d::Zero(), flags),
               std::invalid_argument);
}

TEST(OccupancyGrid2D, OutsideCellsReadAsOccupiedAndSetWorks) {
  OccupancyGrid2D grid(4, 3, 0.1, Eigen::Vector2d::Zero());
  EXPECT_EQ(grid.at(1, 1), CellState::kUnknown);
  EXPECT_EQ(grid.at(-1, 0), CellState::kOccupied);
  EXPECT_EQ(grid.at(0, 3), CellState::kOccupied);
  grid.set(2, 1, CellState::kFree);
  EXPECT_EQ(grid.at(2, 1), CellState::kFree);
  EXPECT_EQ(grid.cells()[grid.index(2, 1)], CellState::kFree);
  EXPECT_EQ(grid.index(2, 1), 6U);
}

}  // namespace
}  // namespace aerobat::mapping
