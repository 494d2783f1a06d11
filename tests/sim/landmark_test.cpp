#include "aerobat/sim/landmark_camera.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "aerobat/sim/stereo_camera.hpp"
#include "test_worlds.hpp"

namespace aerobat::sim {
namespace {

using testing::BoxWorld;

const LandmarkObservation* find(const LandmarkFrame& f, int id) {
  for (int i = 0; i < f.count; ++i) {
    if (f.observations[static_cast<std::size_t>(i)].id == id) return &f.observations[static_cast<std::size_t>(i)];
  }
  return nullptr;
}

CameraOptions noiseless() {
  CameraOptions o;
  o.landmark_noise_sigma = 0.0;
  return o;
}

TEST(LandmarkCamera, ProjectsVisibleAndDropsHiddenLandmarks) {
  const World world = BoxWorld().world({
      {4.9, 1.0, 1.5},    // 0: straight ahead on the far wall
      {4.9, -0.25, 1.5},  // 1: far wall, to the right
      {-0.9, 1.0, 1.5},   // 2: behind the camera
      {4.9, 1.0, 2.95},   // 3: above the image
      {1.5, -0.1, 1.5},   // 4: pillar face x = 1.5 (seen when facing -x)
      {1.0, -0.25, 1.5},  // 5: pillar face x = 1.0, hidden behind the pillar from x = 3
  });
  LandmarkCamera cam(world, noiseless(), 1);
  const model::PinholeIntrinsics& k = cam.rig().intrinsics();
  LandmarkFrame f;
  cam.observe(77, {3.0, 1.0, 1.5}, 0.0, f);
  EXPECT_EQ(f.header.t_sample_ns, 77);
  EXPECT_EQ(f.count, 2);
  const LandmarkObservation* a = find(f, 0);
  const LandmarkObservation* b = find(f, 1);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  // Closed form: depth 1.9 m; camera x points to -y; the right camera sits at y = 0.88.
  EXPECT_NEAR(a->uv_left.x(), k.cx, 1e-12);
  EXPECT_NEAR(a->uv_left.y(), k.cy, 1e-12);
  EXPECT_NEAR(a->uv_right.x(), k.cx - k.fx * 0.12 / 1.9, 1e-12);
  EXPECT_NEAR(a->uv_right.y(), k.cy, 1e-12);
  EXPECT_NEAR(b->uv_left.x(), k.cx + k.fx * 1.25 / 1.9, 1e-12);
  EXPECT_NEAR(b->uv_right.x(), k.cx + k.fx * 1.13 / 1.9, 1e-12);
  EXPECT_NEAR(a->uv_left.x() - a->uv_right.x(), f.fx * f.baseline_m / 1.9, 1e-12);  // eq. 2.4

  // Facing -x: the near pillar face is seen, the far one is hidden behind the pillar.
  cam.observe(78, {3.0, 1.0, 1.5}, std::numbers::pi, f);
  EXPECT_NE(find(f, 4), nullptr);
  EXPECT_EQ(find(f, 5), nullptr);
  EXPECT_NE(find(f, 2), nullptr);  // the -x wall, now in front, above the pillar's line
  EXPECT_FALSE(cam.lineOfSight({3.0, 1.0, 1.5}, {1.0, -0.25, 1.5}));
  EXPECT_TRUE(cam.lineOfSight({3.0, 1.0, 1.5}, {1.5, -0.1, 1.5}));
}

TEST(LandmarkCamera, PixelNoiseHasTheConfiguredSigma) {
  const World world = BoxWorld().world({{4.9, 1.0, 1.5}});
  CameraOptions o;
  o.landmark_noise_sigma = 0.7;
  LandmarkCamera cam(world, o, 3);
  const model::PinholeIntrinsics& k = cam.rig().intrinsics();
  const int n = 20000;
  double s = 0, s2 = 0;
  LandmarkFrame f;
  for (int i = 0; i < n; ++i) {
    cam.observe(i, {3.0, 1.0, 1.5}, 0.0, f);
    ASSERT_EQ(f.count, 1);
    const double e = f.observations[0].uv_left.x() - k.cx;
    s += e;
    s2 += e * e;
  }
  EXPECT_NEAR(s / n, 0.0, 4.0 * 0.7 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(s2 / n), 0.7, 0.7 * 0.03);
}

TEST(LandmarkCamera, AgreesWithTheRenderedDepthInTheHallway) {
  const World world = World::loadFile(testing::shippedWorld("hallway"));
  const CameraOptions o = noiseless();
  LandmarkCamera lm(world, o, 1);
  StereoCamera cam(world, o, 1);
  int seen = 0, hidden = 0, seen_ok = 0, hidden_ok = 0;
  for (const auto& [p, yaw] : std::vector<std::pair<Eigen::Vector3d, double>>{
           {{8.0, 9.6, 1.5}, 0.0}, {{27.0, 9.6, 1.5}, 0.5}, {{31.6, 12.0, 1.5}, 1.57}, {{31.6, 26.0, 1.5}, 0.3}}) {
    LandmarkFrame f;
    lm.observe(0, p, yaw, f);
    core::StereoFrame frame;
    StereoTruth truth;
    cam.render(0, p, yaw, frame, &truth);
    const model::CameraPose left = model::StereoRig::leftPose(p, yaw);
    for (std::size_t id = 0; id < world.landmarks().size(); ++id) {
      const Eigen::Vector3d& q = world.landmarks()[id];
      const auto uv = lm.rig().project(left, q);
      const auto uv_r = lm.rig().project(lm.rig().rightPose(p, yaw), q);
      if (!uv || !uv_r) continue;
      const double z = left.toCamera(q).z();
      const double depth = truth.depth.at(static_cast<int>(std::lround(uv->y())), static_cast<int>(std::lround(uv->x())));
      if (find(f, static_cast<int>(id)) != nullptr) {
        ++seen;
        seen_ok += std::abs(depth - z) < 0.05 * z ? 1 : 0;  // the pixel sees the landmark's wall
      } else {
        ++hidden;
        hidden_ok += depth < z - 0.05 ? 1 : 0;  // something nearer covers it
      }
    }
  }
  EXPECT_GT(seen, 20);
  EXPECT_GT(hidden, 5);
  EXPECT_GE(seen_ok, 0.9 * seen);
  EXPECT_GE(hidden_ok, 0.9 * hidden);
}

TEST(LandmarkCamera, StraightFeaturesGroupIsSeenOnTheLeft) {
  const World world = World::loadFile(testing::shippedWorld("straight_features"));
  ASSERT_EQ(world.landmarks().size(), 12U);
  LandmarkCamera cam(world, noiseless(), 1);
  LandmarkFrame f;
  cam.observe(0, {8.0, 2.6, 1.5}, 0.0, f);
  EXPECT_EQ(f.count, 12);
  for (int i = 0; i < f.count; ++i) EXPECT_LT(f.observations[static_cast<std::size_t>(i)].uv_left.x(), f.cx);  // left half
  cam.observe(0, {20.0, 2.6, 1.5}, 0.0, f);  // past the group
  EXPECT_EQ(f.count, 0);
}

TEST(LandmarkCamera, FullFrameCountsDropped) {
  std::vector<Eigen::Vector3d> many;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 10; ++j) many.emplace_back(4.9, 0.2 + 0.08 * i, 0.6 + 0.18 * j);
  }
  const World world = BoxWorld().world(many);
  LandmarkCamera cam(world, noiseless(), 1);
  LandmarkFrame f;
  cam.observe(0, {2.0, 1.0, 1.5}, 0.0, f);
  EXPECT_EQ(f.count, LandmarkFrame::kMaxLandmarks);
  EXPECT_EQ(f.dropped, 200 - LandmarkFrame::kMaxLandmarks);
}

}  // namespace
}  // namespace aerobat::sim
