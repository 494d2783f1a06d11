// What the estimator hands the perception-aware planner (feature_window.hpp): stereo features
// triangulated in W, the per-frame visibility from pixels, and the window of recent features.
#include "aerobat/estimation/feature_window.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "aerobat/estimation/stereo_camera_model.hpp"
#include "aerobat/model/camera_rig.hpp"

namespace aerobat::estimation {
namespace {

StereoIntrinsics intrinsics() {
  StereoIntrinsics k;
  k.fx = k.fy = 300.0;
  k.cx = 320.0;
  k.cy = 240.0;
  k.baseline_m = 0.1;
  return k;
}

/// The left-camera pose of a level body at p looking along yaw.
model::CameraPose cameraAt(const Eigen::Vector3d& p, double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return StereoCameraModel::leftCamera(R, p);
}

/// The feature a stereo pair sees of p_W from `cam` (exact pixels).
StereoFeature observe(const model::CameraPose& cam, const Eigen::Vector3d& p_W, std::int64_t id) {
  StereoCameraModel m(intrinsics());
  Eigen::Vector4d uv;
  EXPECT_TRUE(m.project(cam, p_W, uv));
  StereoFeature f;
  f.id = id;
  f.uv_left = uv.head<2>();
  f.uv_right = uv.tail<2>();
  return f;
}

TEST(FeatureWindow, TriangulationInvertsTheRigsProjection) {
  for (const double yaw : {0.0, 0.7, -2.5}) {
    const model::CameraPose cam = cameraAt({1.0, -2.0, 1.5}, yaw);
    for (const Eigen::Vector3d& rel : {Eigen::Vector3d(4, 0.5, 0.3), Eigen::Vector3d(8, -2, -0.5)}) {
      const Eigen::Vector3d p_W = cam.p_CinW + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * rel;
      Eigen::Vector3d back;
      ASSERT_TRUE(triangulateStereo(intrinsics(), observe(cam, p_W, 1), cam, back));
      EXPECT_LT((back - p_W).norm(), 1e-9) << "yaw " << yaw;
    }
  }
}

TEST(FeatureWindow, RefusesZeroOrNegativeDisparityAndBadIntrinsics) {
  StereoFeature f;
  f.uv_left = {300, 200};
  f.uv_right = {300.2, 200};  // 0.2 px the wrong way
  Eigen::Vector3d p;
  EXPECT_FALSE(triangulateStereo(intrinsics(), f, cameraAt({0, 0, 1}, 0), p));
  f.uv_right = {290, 200};
  EXPECT_TRUE(triangulateStereo(intrinsics(), f, cameraAt({0, 0, 1}, 0), p));
  EXPECT_FALSE(triangulateStereo(StereoIntrinsics{}, f, cameraAt({0, 0, 1}, 0), p));
}

TEST(FeatureWindow, FrameVisibilityReadsTheAngleFromThePixels) {
  FeatureFrame frame;
  frame.intrinsics = intrinsics();
  StereoFeature centre;
  centre.uv_left = {320, 240};
  frame.features.push_back(centre);  // on the axis: σ = 1
  StereoFeature edge;
  const double theta = 0.375;  // half of θ_max: σ = ½(cos(π/2) + 1) = ½
  edge.uv_left = {320 + 300.0 * std::tan(theta), 240};
  frame.features.push_back(edge);
  StereoFeature outside;
  outside.uv_left = {320, 240 + 300.0 * std::tan(0.8)};  // beyond θ_max = 0.75: 0
  frame.features.push_back(outside);
  EXPECT_NEAR(frameVisibility(frame, 0.75), 1.5, 1e-12);
  EXPECT_NEAR(visibilityOfAngle(0.0, 0.75), 1.0, 1e-15);
  EXPECT_EQ(visibilityOfAngle(0.75, 0.75), 0.0);
  EXPECT_EQ(frameVisibility(FeatureFrame{}, 0.75), 0.0);
}

TEST(FeatureWindow, KeepsTheNewestObservationOfEachIdWithinTheWindow) {
  FeatureWindow w(0.2);
  const model::CameraPose cam = cameraAt({0, 0, 1.5}, 0.0);
  const auto frameAt = [&](double t_s, std::initializer_list<std::pair<std::int64_t, Eigen::Vector3d>> fs) {
    FeatureFrame f;
    f.header.t_sample_ns = core::secondsToNs(t_s);
    f.intrinsics = intrinsics();
    for (const auto& [id, p] : fs) f.features.push_back(observe(cam, p, id));
    return f;
  };
  w.add(frameAt(1.0, {{1, {5, 1, 1.5}}, {2, {5, -1, 1.5}}}), cam);
  w.add(frameAt(1.1, {{2, {6, -1, 1.5}}, {3, {7, 0, 2}}}), cam);
  EXPECT_EQ(w.size(), 3u);
  // Newest first, in the frame's order; id 2 only at its newer position.
  std::vector<Eigen::Vector3d> r = w.recent(core::secondsToNs(1.15), 10);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_LT((r[0] - Eigen::Vector3d(6, -1, 1.5)).norm(), 1e-9);
  EXPECT_LT((r[1] - Eigen::Vector3d(7, 0, 2)).norm(), 1e-9);
  EXPECT_LT((r[2] - Eigen::Vector3d(5, 1, 1.5)).norm(), 1e-9);
  EXPECT_EQ(w.recent(core::secondsToNs(1.15), 1).size(), 1u);
  // 0.25 s after the first frame it has left the window; the second is still in.
  r = w.recent(core::secondsToNs(1.25), 10);
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(w.size(), 2u);
  EXPECT_TRUE(w.recent(core::secondsToNs(2.0), 10).empty());
}

}  // namespace
}  // namespace aerobat::estimation
