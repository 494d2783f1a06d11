#include "aerobat/planning/exit_heading.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "aerobat/core/rotation.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"
#include "aerobat/planning/nmpc_planner.hpp"

namespace aerobat::planning {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid2D;

constexpr double kPi = 3.14159265358979323846;

/// 20 m × 20 m at 0.1 m: an L corner of 4 m corridors, a leg along +x (y ∈ [2, 6],
/// x ∈ [0, 18]) and a leg along +y (x ∈ [14, 18], y ∈ [2, 20]), rock elsewhere.
OccupancyGrid2D corner() {
  OccupancyGrid2D grid(200, 200, 0.1, Eigen::Vector2d::Zero(), CellState::kOccupied);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      const bool leg1 = p.x() < 18.0 && p.y() > 2.0 && p.y() < 6.0;
      const bool leg2 = p.x() > 14.0 && p.x() < 18.0 && p.y() > 2.0;
      if (leg1 || leg2) grid.set(c, r, CellState::kFree);
    }
  }
  return grid;
}

class ExitHeadingTest : public ::testing::Test {
 protected:
  mapping::DistanceField2D field_{corner(), mapping::UnknownPolicy::kOccupied};
  ExitHeadingOptions options_{.clear_m = 5.0};
  double radius_ = 0.55;
};

TEST_F(ExitHeadingTest, RaysStopWhereTheClearanceEnds) {
  // From the leg's middle along +x the outer wall (x = 18) is 18 − 4 − 0.55 m away.
  const double free_m = freeRayLength(field_, {4.0, 4.0}, 0.0, radius_, 50.0, 0.1);
  EXPECT_NEAR(free_m, 18.0 - 4.0 - radius_, 0.15);
  EXPECT_DOUBLE_EQ(freeRayLength(field_, {4.0, 4.0}, 0.0, radius_, 5.0, 0.1), 5.0);  // capped
  EXPECT_DOUBLE_EQ(freeRayLength(field_, {4.0, 2.1}, 0.0, radius_, 5.0, 0.1), 0.0);  // starts too close
}

TEST_F(ExitHeadingTest, StraightOnWhenTheWayAheadIsClear) {
  EXPECT_NEAR(exitHeading(field_, {4.0, 4.0}, 0.0, radius_, options_), 0.0, 1e-12);
  EXPECT_NEAR(exitHeading(field_, {16.0, 8.0}, 0.5 * kPi, radius_, options_), 0.5 * kPi, 1e-12);
}

TEST_F(ExitHeadingTest, InACornerItTurnsUpTheNextLeg) {
  // In the corner at 45°, 1.3 m from the outer wall: straight on meets it; the way on is the
  // +y leg, so the exit heading turns left to about its direction, and no further than needed.
  const double h = exitHeading(field_, {16.7, 5.5}, 0.25 * kPi, radius_, options_);
  EXPECT_GT(h, 0.25 * kPi + 0.2);
  EXPECT_LE(h, 0.5 * kPi + options_.step_rad + 1e-9);
  EXPECT_GE(freeRayLength(field_, {16.7, 5.5}, h, radius_, options_.clear_m, 0.1), options_.clear_m);
}

TEST_F(ExitHeadingTest, NoWayOutGivesTheLongestRayAndZeroClearGivesNone) {
  // From the +x leg no heading is 30 m clear (the leg ends 14 m ahead): the longest ray wins.
  ExitHeadingOptions far = options_;
  far.clear_m = 30.0;
  const double h = exitHeading(field_, {4.0, 4.0}, 0.3, radius_, far);
  ASSERT_TRUE(std::isfinite(h));
  const double best = freeRayLength(field_, {4.0, 4.0}, h, radius_, 30.0, 0.1);
  for (double turn = -far.max_turn_rad; turn <= far.max_turn_rad; turn += far.step_rad) {
    EXPECT_LE(freeRayLength(field_, {4.0, 4.0}, 0.3 + turn, radius_, 30.0, 0.1), best + 1e-9) << turn;
  }
  ExitHeadingOptions off = options_;
  off.clear_m = 0.0;
  EXPECT_TRUE(std::isnan(exitHeading(field_, {4.0, 4.0}, 0.0, radius_, off)));
  EXPECT_TRUE(std::isnan(exitHeading(field_, {NAN, 4.0}, 0.0, radius_, options_)));
}

TEST(RecoveryAndExitKeys, OffByDefaultAndValidatedNamingTheKey) {
  const core::ConfigNode control = core::ConfigNode::parse("{}", "test");
  const NmpcOptions d = NmpcOptions::fromConfig(core::ConfigNode::parse("{}", "test"), control);
  EXPECT_FALSE(d.recovery);  // off by default (docs/usage.md: within noise)
  EXPECT_EQ(d.recovery_final_box, recoveryFinalBox());
  EXPECT_DOUBLE_EQ(d.exit.clear_m, 0.0);  // off
  EXPECT_DOUBLE_EQ(d.exit.max_turn_rad, 2.0);
  const NmpcOptions set = NmpcOptions::fromConfig(
      core::ConfigNode::parse("{recovery: true, exit_clear_m: 4, exit_max_turn_rad: 1.5, "
                              "recovery_final_box: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]}",
                              "test"),
      control);
  EXPECT_TRUE(set.recovery);
  EXPECT_DOUBLE_EQ(set.exit.clear_m, 4.0);
  EXPECT_DOUBLE_EQ(set.exit.max_turn_rad, 1.5);
  EXPECT_EQ(set.recovery_final_box, StateBox::Ones());
  for (const char* bad : {"{exit_clear_m: -1}", "{exit_max_turn_rad: 4}", "{recovery_final_box: [1, 2]}",
                          "{recovery_final_box: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, -1]}", "{recovery: 3}"}) {
    try {
      (void)NmpcOptions::fromConfig(core::ConfigNode::parse(bad, "test"), control);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::ConfigError& e) {
      const std::string what = e.what();
      const bool named = what.find("exit_") != std::string::npos || what.find("recovery") != std::string::npos;
      EXPECT_TRUE(named) << bad << ": " << what;
    }
  }
}

}  // namespace
}  // namespace aerobat::planning
