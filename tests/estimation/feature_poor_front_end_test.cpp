// The stereo front end in a feature-poor world (wall_texture, issue 17): along the same
// straight flight it tracks fewer features the smaller the textured share of the surfaces.
#include <gtest/gtest.h>

#include <cmath>

#include "aerobat/estimation/stereo_front_end.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"
#include "flight_fixture.hpp"

namespace aerobat::estimation {
namespace {

/// Mean features per frame over 15 frames at 30 Hz flying +x at 6 m/s down the hallway's
/// first straight.
double featuresPerFrame(const sim::World& world) {
  StereoFrontEnd fe(FrontEndOptions{});
  sim::StereoCamera camera(world, sim::CameraOptions{}, 1);
  constexpr int kFrames = 15;
  double mean = 0.0;
  for (int k = 0; k < kFrames; ++k) {
    const auto frame = camera.render(k * 33'333'333LL, Eigen::Vector3d(8.0 + 0.2 * k, 9.6, 1.5), 0.0);
    mean += static_cast<double>(fe.process(*frame).features.size()) / kFrames;
  }
  return mean;
}

TEST(StereoFrontEnd, TracksFewerFeaturesTheFewerPatchesAWorldHas) {
  const sim::World full = sim::World::loadFile(testing::sourcePath("config/worlds/hallway.yaml"));
  const sim::World poor = sim::World::loadFile(testing::sourcePath("config/worlds/hallway_feature_poor.yaml"));
  ASSERT_EQ(poor.wallTexture().patch_fraction, 0.1);
  sim::WallTextureOptions scarce = poor.wallTexture();
  scarce.patch_fraction = 0.03;
  const double n_full = featuresPerFrame(full);
  const double n_poor = featuresPerFrame(poor);
  const double n_scarce = featuresPerFrame(full.withWallTexture(scarce));
  // Full texture fills the front end's quota (150); patch edges are corners too, so 10 % of
  // the area still gives about half of it.
  EXPECT_GT(n_full, 140.0);
  EXPECT_LT(n_poor, 0.7 * n_full) << n_poor << " vs " << n_full;
  EXPECT_LT(n_scarce, 0.25 * n_full) << n_scarce << " vs " << n_full;
  EXPECT_LT(n_scarce, n_poor);
  EXPECT_GT(n_scarce, 0.0);  // the patches still give some
}

}  // namespace
}  // namespace aerobat::estimation
