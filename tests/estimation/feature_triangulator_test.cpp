#include "aerobat/estimation/feature_triangulator.hpp"

#include <gtest/gtest.h>

#include "aerobat/core/random.hpp"
#include "aerobat/core/rotation.hpp"

namespace aerobat::estimation {
namespace {

const StereoIntrinsics kRig{171.7, 171.7, 159.5, 119.5, 0.12};

struct Scene {
  std::vector<FeatureObservation> obs;
  std::vector<CameraPoseW> cams;
};

/// m cameras flying along +x past a point p_W, with pixel noise sigma.
Scene observe(const Eigen::Vector3d& p_W, int m, double sigma, std::uint64_t seed) {
  const StereoCameraModel model(kRig);
  core::Rng rng(seed);
  Scene s;
  for (int i = 0; i < m; ++i) {
    const Eigen::Matrix3d R = core::eulerToRotation<double>(Eigen::Vector3d(0.2, -0.1, 0.05 * i));
    const CameraPoseW cam = StereoCameraModel::leftCamera(R, Eigen::Vector3d(0.2 * i, 0.0, 1.5));
    Eigen::Vector4d uv;
    EXPECT_TRUE(model.project(cam, p_W, uv));
    FeatureObservation o;
    o.clone_id = static_cast<std::uint64_t>(i);
    o.uv_left = uv.head<2>() + sigma * Eigen::Vector2d(rng.normal(), rng.normal());
    o.uv_right = uv.tail<2>() + sigma * Eigen::Vector2d(rng.normal(), rng.normal());
    s.obs.push_back(o);
    s.cams.push_back(cam);
  }
  return s;
}

TEST(FeatureTriangulator, RecoversThePointWithoutNoise) {
  const Eigen::Vector3d p(6.0, 1.6, 2.1);
  const Scene s = observe(p, 8, 0.0, 1);
  const auto t = triangulate(s.obs, s.cams, StereoCameraModel(kRig), TriangulationOptions{});
  ASSERT_TRUE(t.has_value());
  EXPECT_LT((t->p_W - p).norm(), 1e-6);
  EXPECT_LT(t->rms_px, 1e-6);
}

TEST(FeatureTriangulator, SingleStereoObservationGivesDepthFromDisparity) {
  const Eigen::Vector3d p(4.0, -0.5, 1.2);
  const Scene s = observe(p, 1, 0.0, 1);
  const auto t = triangulate(s.obs, s.cams, StereoCameraModel(kRig), TriangulationOptions{});
  ASSERT_TRUE(t.has_value());
  EXPECT_LT((t->p_W - p).norm(), 1e-6);
}

TEST(FeatureTriangulator, NoisyErrorShrinksWithTrackLength) {
  const Eigen::Vector3d p(7.0, 1.6, 1.0);
  double err3 = 0.0, err10 = 0.0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Scene a = observe(p, 3, 0.5, seed), b = observe(p, 10, 0.5, seed);
    const auto ta = triangulate(a.obs, a.cams, StereoCameraModel(kRig), TriangulationOptions{});
    const auto tb = triangulate(b.obs, b.cams, StereoCameraModel(kRig), TriangulationOptions{});
    ASSERT_TRUE(ta && tb);
    err3 += (ta->p_W - p).norm() / 50;
    err10 += (tb->p_W - p).norm() / 50;
    EXPECT_LT(tb->rms_px, 1.0);
  }
  EXPECT_LT(err10, err3);
  EXPECT_LT(err10, 0.25);  // 7 m away: ~3 px disparity
}

TEST(FeatureTriangulator, RejectsPointsOutOfRangeOrInconsistent) {
  const Eigen::Vector3d p(6.0, 1.6, 2.1);
  Scene s = observe(p, 5, 0.0, 1);
  TriangulationOptions near_only;
  near_only.max_depth_m = 3.0;
  EXPECT_FALSE(triangulate(s.obs, s.cams, StereoCameraModel(kRig), near_only).has_value());
  s.obs[2].uv_left.x() += 25.0;  // one gross outlier
  s.obs[2].uv_right.x() += 25.0;
  EXPECT_FALSE(triangulate(s.obs, s.cams, StereoCameraModel(kRig), TriangulationOptions{}).has_value());
  EXPECT_FALSE(triangulate({}, {}, StereoCameraModel(kRig), TriangulationOptions{}).has_value());
}

}  // namespace
}  // namespace aerobat::estimation
