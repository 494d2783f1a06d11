#include <gtest/gtest.h>

#include <iostream>

#include "aerobat/estimation/s_ukf_lg.hpp"
#include "flight_runner.hpp"

namespace aerobat::estimation {
namespace {

TEST(SUkfLgRendered, HallwayCornerFlightStaysBoundedWhileDeadReckoningDiverges) {
  // The full stack of issue 8: rendered stereo pairs of the thesis hallway (textured walls,
  // floor, ceiling), the image front end, and the filter, over the 9 s flight around the first
  // corner (6 m/s, 3 m/s through the 90 degree turn), truth from the simulator.
  const sim::World world = sim::World::loadFile(testing::sourcePath("config/worlds/hallway.yaml"));
  for (const std::uint64_t seed : {1U, 2U}) {
    testing::RunOptions o;
    o.camera = testing::Camera::kRendered;
    o.seed = seed;
    const testing::RunResult r = testing::runFlight(world, o);
    ASSERT_EQ(r.status.health, EstimatorHealth::kOk);
    const testing::RunSample& end = r.last();
    std::cout << "seed " << seed << ": S-UKF-LG max position error " << r.max_pos_err << " m, final "
              << end.pos_err.norm() << " m (sigma " << std::sqrt(end.P.block<3, 3>(6, 6).trace())
              << " m), final attitude error " << end.att_err.norm() << " rad; dead reckoning final "
              << end.dr_pos_err << " m; " << r.stats.features_used << " features used, "
              << r.stats.features_gated << " gated, " << r.stats.updates << " updates\n";
    EXPECT_LT(r.max_pos_err, 0.5);
    EXPECT_LT(end.att_err.norm(), 0.08);
    EXPECT_GT(end.dr_pos_err, 5.0);
    EXPECT_GT(r.stats.updates, 250U);  // nearly every one of the 271 frames
  }
}

}  // namespace
}  // namespace aerobat::estimation
