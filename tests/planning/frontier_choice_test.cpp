#include "aerobat/planning/frontier_choice.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/planning/known_space.hpp"
#include "aerobat/planning/nmpc_planner.hpp"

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

TEST(KnownSpace, DilationFreesUnknownCellsNearSeenFreeSpaceAndKeepsTheWalls) {
  const OccupancyGrid2D g = seenCorridor(false);  // free x in [2, 20], unknown beyond
  const OccupancyGrid2D d = withFreeDilation(g, 1.0);
  EXPECT_EQ(d.at(d.worldToCell(P(20.55, 9.6))), CellState::kFree);     // 0.55 m into the unknown end
  EXPECT_EQ(d.at(d.worldToCell(P(20.95, 9.6))), CellState::kFree);     // 0.95 m
  EXPECT_EQ(d.at(d.worldToCell(P(21.15, 9.6))), CellState::kUnknown);  // 1.15 m: beyond
  EXPECT_EQ(d.at(d.worldToCell(P(10.0, 11.3))), CellState::kOccupied);  // a seen wall stays a wall
  EXPECT_EQ(d.at(d.worldToCell(P(10.0, 9.6))), CellState::kFree);
  EXPECT_EQ(d.count(CellState::kOccupied), g.count(CellState::kOccupied));
  // Off: the grid unchanged, and knownSpaceField with dilation 0 is the field without it.
  const OccupancyGrid2D off = withFreeDilation(g, 0.0);
  EXPECT_TRUE(std::equal(off.cells().begin(), off.cells().end(), g.cells().begin(), g.cells().end()));
  const mapping::DistanceField2D plain = knownSpaceField(g, P(8.0, 9.6), 0.8);
  const mapping::DistanceField2D zero = knownSpaceField(g, P(8.0, 9.6), 0.8, 0.0);
  for (const double x : {10.0, 19.9, 20.5, 25.0}) EXPECT_EQ(plain.distance(P(x, 9.6)), zero.distance(P(x, 9.6)));
  // On: the unknown end is an obstacle 1 m further out, so the point just short of it has
  // clearance where it had none; space beyond the dilation is still an obstacle.
  const mapping::DistanceField2D dilated = knownSpaceField(g, P(8.0, 9.6), 0.8, 1.0);
  EXPECT_LT(plain.distance(P(19.9, 9.6)), 0.15);
  EXPECT_GT(dilated.distance(P(19.9, 9.6)), 0.9);
  EXPECT_LT(dilated.distance(P(25.0, 9.6)), 0.0);
}

TEST(KnownSpace, DilationOpensAShadowNarrowerThanTwiceItAndNotAWideOne) {
  // Seen free floor with two unknown strips (shadows): 1.2 m and 3 m wide.
  OccupancyGrid2D g(200, 100, 0.1, P::Zero(), CellState::kFree);
  fill(g, 5.0, 2.0, 6.2, 8.0, CellState::kUnknown);
  fill(g, 12.0, 2.0, 15.0, 8.0, CellState::kUnknown);
  const OccupancyGrid2D d = withFreeDilation(g, 1.0);
  EXPECT_EQ(d.at(d.worldToCell(P(5.6, 5.0))), CellState::kFree);       // the narrow shadow's middle
  EXPECT_EQ(d.at(d.worldToCell(P(13.5, 5.0))), CellState::kUnknown);   // the wide one's middle
  EXPECT_EQ(d.at(d.worldToCell(P(12.5, 5.0))), CellState::kFree);      // its edge
}

TEST(KnownSpace, AFreeDiscAtTheGoalMakesItReachableOnceTheMapTouchesTheDisc) {
  // planner.goal_free_radius_m: the corridor is seen free to x = 20; the goal lies 1 m beyond,
  // in unknown space. As seen, the chooser heads for the far end's frontier; with the 1.5 m disc
  // around the goal set free, the goal is reachable through free space and needs no frontier.
  const OccupancyGrid2D g = seenCorridor(false);
  const P goal(21.0, 9.6);
  EXPECT_TRUE(anyUnknownWithin(g, goal, 1.5));
  EXPECT_FALSE(anyUnknownWithin(g, P(10.0, 9.6), 1.5));  // inside the seen corridor
  EXPECT_FALSE(anyUnknownWithin(g, goal, 0.0));
  FrontierChooser chooser;
  const Scene seen(g);
  const auto as_seen = chooser.choose(seen.grid, seen.field, seen.frontiers, kVehicle, kEast, goal);
  ASSERT_TRUE(as_seen);
  EXPECT_NEAR(as_seen->target_W.x(), 19.95, 0.2);

  const OccupancyGrid2D carved = withVehicleFootprint(g, goal, 1.5);
  EXPECT_FALSE(anyUnknownWithin(carved, goal, 1.5));
  EXPECT_EQ(carved.at(carved.worldToCell(P(22.4, 9.6))), CellState::kFree);
  EXPECT_EQ(carved.at(carved.worldToCell(P(22.7, 9.6))), CellState::kUnknown);
  chooser.reset();
  const Scene with_disc(carved);
  EXPECT_FALSE(chooser.choose(with_disc.grid, with_disc.field, with_disc.frontiers, kVehicle, kEast, goal));

  // The key: off by default, validated.
  const core::ConfigNode control = core::ConfigNode::parse("{}", "test");
  EXPECT_DOUBLE_EQ(NmpcOptions().goal_free_radius_m, 0.0);
  EXPECT_DOUBLE_EQ(
      NmpcOptions::fromConfig(core::ConfigNode::parse("{goal_free_radius_m: 1.5}", "test"), control).goal_free_radius_m,
      1.5);
  EXPECT_THROW((void)NmpcOptions::fromConfig(core::ConfigNode::parse("{goal_free_radius_m: -1}", "test"), control),
               core::ConfigError);
}

TEST(KnownSpace, DilationIsAPlannerKeyOffByDefaultOnlyInOpenSpaceAndValidated) {
  const core::ConfigNode control = core::ConfigNode::parse("{}", "test");
  EXPECT_DOUBLE_EQ(NmpcOptions::fromConfig(core::ConfigNode::parse("{}", "test"), control).known_space_dilation_m, 0.0);
  EXPECT_DOUBLE_EQ(
      NmpcOptions::fromConfig(core::ConfigNode::parse("{known_space_dilation_m: 1}", "test"), control).known_space_dilation_m,
      1.0);
  // Only in open space: at least known_space_dilation_open_m (2 m) from every wall seen.
  const NmpcOptions on =
      NmpcOptions::fromConfig(core::ConfigNode::parse("{known_space_dilation_m: 1}", "test"), control);
  EXPECT_DOUBLE_EQ(on.known_space_dilation_open_m, 2.0);
  EXPECT_DOUBLE_EQ(on.knownSpaceDilation(1.9), 0.0);  // a corridor up to 3.8 m wide, or near a wall
  EXPECT_DOUBLE_EQ(on.knownSpaceDilation(2.5), 1.0);  // a room
  const NmpcOptions everywhere = NmpcOptions::fromConfig(
      core::ConfigNode::parse("{known_space_dilation_m: 1, known_space_dilation_open_m: 0}", "test"), control);
  EXPECT_DOUBLE_EQ(everywhere.knownSpaceDilation(0.3), 1.0);
  EXPECT_DOUBLE_EQ(NmpcOptions().knownSpaceDilation(10.0), 0.0);  // off by default
  EXPECT_THROW((void)NmpcOptions::fromConfig(core::ConfigNode::parse("{known_space_dilation_open_m: -1}", "test"), control),
               core::ConfigError);
  try {
    (void)NmpcOptions::fromConfig(core::ConfigNode::parse("{known_space_dilation_m: -0.5}", "test"), control);
    FAIL() << "a negative dilation was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("known_space_dilation_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerobat::planning
