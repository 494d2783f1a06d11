#include "aerobat/planning/frontier_choice.hpp"

#include <gtest/gtest.h>

#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/planning/known_space.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;
using P = Eigen::Vector2d;

void fill(OccupancyGrid2D& g, double x0, double y0, double x1, double y1, CellState s) {
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const P p = g.cellCenter(c, r);
      if (p.x() >= x0 && p.x() < x1 && p.y() >= y0 && p.y() < y1) g.set(c, r, s);
    }
  }
}

/// 40 m × 30 m at 0.1 m, unknown everywhere except a seen corridor y in [8, 11.2] (walls
/// 0.3 m thick just outside it) from x = 2 to x = 20 (free), unknown beyond x = 20: the far
/// end is one frontier. With `side_opening`, the north wall has a gap at x in [14, 17.2]
/// (unknown beyond it): a second frontier on the left.
OccupancyGrid2D seenCorridor(bool side_opening) {
  OccupancyGrid2D g(400, 300, 0.1, P::Zero(), CellState::kUnknown);
  fill(g, 2.0, 7.7, 20.0, 8.0, CellState::kOccupied);
  fill(g, 2.0, 11.2, 20.0, 11.5, CellState::kOccupied);
  fill(g, 1.7, 7.7, 2.0, 11.5, CellState::kOccupied);
  fill(g, 2.0, 8.0, 20.0, 11.2, CellState::kFree);
  if (side_opening) fill(g, 14.0, 11.2, 17.2, 11.5, CellState::kFree);
  return g;
}

struct Scene {
  OccupancyGrid2D grid;
  mapping::DistanceField2D field;
  mapping::FrontierSet frontiers;
  explicit Scene(OccupancyGrid2D g)
      : grid(std::move(g)), field(grid, mapping::UnknownPolicy::kFree),
        frontiers(mapping::FrontierSearch().find(grid, P(8.0, 9.6))) {}
  [[nodiscard]] std::int32_t groupNear(const P& p) const {
    return frontiers.groupAt(grid.worldToCell(p));
  }
};

const P kVehicle(8.0, 9.6);
const P kEast(1.0, 0.0);

TEST(FrontierChooser, ChoosesTheOpeningThatLeadsTowardsTheGoal) {
  const Scene s(seenCorridor(true));
  ASSERT_GE(s.frontiers.groups.size(), 2U);
  FrontierChooser chooser;
  // Goal north-east: through the left opening is shorter than on past the far end.
  const auto north = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(18.0, 25.0));
  ASSERT_TRUE(north);
  EXPECT_NEAR(north->target_W.y(), 11.35, 0.3);
  EXPECT_GE(north->target_W.x(), 14.0);
  EXPECT_LE(north->target_W.x(), 17.2);
  // Goal straight ahead east: the far end.
  chooser.reset();
  const auto east = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(38.0, 9.6));
  ASSERT_TRUE(east);
  EXPECT_NEAR(east->target_W.x(), 19.95, 0.2);
}

TEST(FrontierChooser, AWallAlreadySeenLengthensTheWayOnFromAnOpening) {
  // Goal south, behind the corridor's south wall. From the left opening the way on must go
  // around the seen corridor, so the far end wins although the opening is nearer.
  const Scene s(seenCorridor(true));
  FrontierChooser chooser;
  const auto c = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(16.0, 2.0));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->group, s.groupNear(P(19.95, 9.6)));
  // With straight lines through the seen walls the opening would win (D 7.8 + 9.4 m against
  // 12.0 + 8.6 m for the far end); around the corridor it costs ~23 m.
  EXPECT_GT(c->cost_m, 20.0);
}

TEST(FrontierChooser, FrontiersBehindTheVehicleAreNotChosen) {
  OccupancyGrid2D g = seenCorridor(false);
  fill(g, 1.7, 7.7, 2.0, 11.5, CellState::kUnknown);  // the west end open: a frontier behind
  const Scene s(std::move(g));
  FrontierChooser chooser;
  // The goal lies west, behind: the west frontier is nearer but behind the heading.
  const auto c = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(0.5, 9.6));
  ASSERT_TRUE(c);
  EXPECT_GT(c->target_W.x(), 19.0);
  // Without a heading, nothing is filtered.
  chooser.reset();
  const auto any = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, P::Zero(), P(0.5, 9.6));
  ASSERT_TRUE(any);
  EXPECT_LT(any->target_W.x(), 2.5);
}

TEST(FrontierChooser, KeepsItsChoiceUntilAnotherIsClearlyBetter) {
  const Scene s(seenCorridor(true));
  FrontierChoiceOptions o;
  o.switch_margin_m = 3.0;
  FrontierChooser chooser(o);
  // Goal far east: the far end is chosen.
  const auto first = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(38.0, 9.6));
  ASSERT_TRUE(first);
  const std::int32_t far_end = first->group;
  EXPECT_FALSE(first->kept);
  // A goal a little north of east makes the opening slightly cheaper, by less than the margin.
  const P goal(30.0, 16.0);
  const auto second = chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, goal);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->group, far_end);
  EXPECT_TRUE(second->kept);
  // Without the history the opening wins on the same map and goal.
  FrontierChooser fresh(o);
  const auto third = fresh.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, goal);
  ASSERT_TRUE(third);
  EXPECT_NE(third->group, far_end);
  EXPECT_LT(third->cost_m, second->cost_m);
}

TEST(FrontierChooser, AGoalInKnownFreeSpaceNeedsNoFrontier) {
  const Scene s(seenCorridor(true));
  FrontierChooser chooser;
  EXPECT_FALSE(chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(18.0, 9.6)));
  EXPECT_TRUE(chooser.choose(s.grid, s.field, s.frontiers, kVehicle, kEast, P(25.0, 9.6)));
}

TEST(FrontierChooser, NothingWithoutFrontiers) {
  OccupancyGrid2D g(100, 100, 0.1, P::Zero(), CellState::kFree);
  const Scene s(std::move(g));
  FrontierChooser chooser;
  EXPECT_FALSE(chooser.choose(s.grid, s.field, s.frontiers, P(5.0, 5.0), kEast, P(9.0, 5.0)));
}

TEST(KnownSpace, TheVehiclesFootprintIsFreeAndOtherUnknownCellsAreObstacles) {
  const OccupancyGrid2D g = seenCorridor(false);
  const P vehicle(19.5, 9.6);  // near the far end's frontier
  const OccupancyGrid2D fp = withVehicleFootprint(g, vehicle, 0.8);
  EXPECT_EQ(fp.at(fp.worldToCell(P(20.2, 9.6))), CellState::kFree);      // unknown within 0.8 m
  EXPECT_EQ(fp.at(fp.worldToCell(P(21.0, 9.6))), CellState::kUnknown);   // beyond
  EXPECT_EQ(fp.at(fp.worldToCell(P(19.5, 11.3))), CellState::kOccupied);  // walls stay
  const mapping::DistanceField2D known = knownSpaceField(g, P(8.0, 9.6), 0.8);
  const mapping::DistanceField2D free_unknown(g, mapping::UnknownPolicy::kFree);
  // In the corridor near the unknown end: close to an obstacle in the known field only.
  EXPECT_LT(known.distance(P(19.9, 9.6)), 0.15);
  EXPECT_GT(free_unknown.distance(P(19.9, 9.6)), 1.4);
  EXPECT_LT(known.distance(P(25.0, 9.6)), 0.0);  // unknown space is inside an obstacle
  EXPECT_NEAR(known.distance(P(10.0, 9.6)), free_unknown.distance(P(10.0, 9.6)), 0.1);
}

}  // namespace
}  // namespace aerobat::planning
