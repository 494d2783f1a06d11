#include "aerobat/model/camera_rig.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"
#include "aerobat/core/rotation.hpp"

namespace aerobat::model {
namespace {

TEST(PinholeIntrinsics, FollowFromTheGeometry) {
  CameraGeometry g;
  g.width = 320;
  g.height = 240;
  g.hfov_rad = 1.5;
  const PinholeIntrinsics k = PinholeIntrinsics::fromGeometry(g);
  EXPECT_DOUBLE_EQ(k.fx, 160.0 / std::tan(0.75));
  EXPECT_DOUBLE_EQ(k.fy, k.fx);
  EXPECT_DOUBLE_EQ(k.cx, 159.5);
  EXPECT_DOUBLE_EQ(k.cy, 119.5);
  // The image edge at half the field of view.
  EXPECT_NEAR(k.project({std::tan(0.75), 0.0, 1.0}).x(), 319.5, 1e-9);
  EXPECT_TRUE(k.contains({-0.5, -0.5}));
  EXPECT_FALSE(k.contains({319.6, 10.0}));
}

TEST(StereoRig, LeftCameraIsLevelAndLooksAlongTheYaw) {
  const double yaw = 0.7;
  const Eigen::Vector3d p(1.0, 2.0, 1.5);
  const CameraPose left = StereoRig::leftPose(p, yaw);
  EXPECT_EQ(left.p_CinW, p);
  const Eigen::Vector3d forward = left.R_CtoW.col(2);
  EXPECT_NEAR((forward - Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((left.R_CtoW.col(1) - Eigen::Vector3d(0.0, 0.0, -1.0)).norm(), 0.0, 1e-15);  // y down
  EXPECT_NEAR((left.R_CtoW.transpose() * left.R_CtoW - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(left.R_CtoW.determinant(), 1.0, 1e-15);
}

TEST(StereoRig, LeftPoseOfBodyIgnoresRollAndPitchAndKeepsTheYawPathBitForBit) {
  const Eigen::Vector3d p(4.0, -1.0, 1.2);
  const Eigen::Vector3d euler(0.3, -0.2, 2.5);  // roll, pitch, yaw
  const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(euler);
  const CameraPose body = StereoRig::leftPoseOfBody(R_BtoW, p);
  // Exactly the yaw path with the yaw read from the rotation (what the estimator relies on).
  const CameraPose by_yaw = StereoRig::leftPose(p, std::atan2(R_BtoW(1, 0), R_BtoW(0, 0)));
  EXPECT_EQ(body.R_CtoW, by_yaw.R_CtoW);
  EXPECT_EQ(body.p_CinW, by_yaw.p_CinW);
  // The gimbal: the body's roll and pitch do not move the camera.
  const CameraPose level = StereoRig::leftPose(p, euler.z());
  EXPECT_NEAR((body.R_CtoW - level.R_CtoW).norm(), 0.0, 1e-14);
}

TEST(StereoRig, RightCameraSitsOneBaselineToTheRightAndDisparityIsBfOverZ) {
  CameraGeometry g;
  g.baseline_m = 0.2;
  const StereoRig rig(g);
  const Eigen::Vector3d p(0.0, 0.0, 1.5);
  const CameraPose left = StereoRig::leftPose(p, 0.0);
  const CameraPose right = rig.rightPose(p, 0.0);
  // Looking along +x, camera x (right) is -y in W.
  EXPECT_NEAR((right.p_CinW - Eigen::Vector3d(0.0, -0.2, 1.5)).norm(), 0.0, 1e-15);
  const Eigen::Vector3d point(4.0, 0.3, 1.4);
  const auto uv_l = rig.project(left, point);
  const auto uv_r = rig.project(right, point);
  ASSERT_TRUE(uv_l && uv_r);
  EXPECT_NEAR(uv_l->x() - uv_r->x(), rig.disparity(4.0), 1e-9);  // thesis eq. 2.4
  EXPECT_NEAR(uv_l->y(), uv_r->y(), 1e-12);                        // rectified pair
  EXPECT_FALSE(rig.project(left, Eigen::Vector3d(-1.0, 0.0, 1.5)));  // behind
  EXPECT_FALSE(rig.project(left, Eigen::Vector3d(1.0, 5.0, 1.5)));   // outside the image
}

TEST(CameraGeometry, FromConfigReadsAndValidatesItsKeys) {
  const auto ok = core::ConfigNode::parse("camera: {width: 640, height: 480, hfov_rad: 1.2, baseline_m: 0.3}", "m.yaml");
  const CameraGeometry g = CameraGeometry::fromConfig(ok.child("camera"));
  EXPECT_EQ(g.width, 640);
  EXPECT_EQ(g.height, 480);
  EXPECT_EQ(g.hfov_rad, 1.2);
  EXPECT_EQ(g.baseline_m, 0.3);
  const auto bad = core::ConfigNode::parse("camera: {baseline_m: 5}", "m.yaml");
  try {
    (void)CameraGeometry::fromConfig(bad.child("camera"));
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: camera.baseline_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerobat::model
