#include "aerobat/sim/stereo_camera.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace aerobat::sim {
namespace {

struct Pose {
  Eigen::Vector3d p;
  double yaw;
};

/// Hallway poses: the start, short of the first corner looking into it, facing a wall
/// obliquely, low over the floor and high under the ceiling.
std::vector<Pose> hallwayPoses() {
  return {{{8.0, 9.6, 1.5}, 0.0},
          {{27.0, 9.6, 1.5}, 0.5},
          {{31.6, 20.0, 1.2}, 2.3},
          {{20.0, 10.2, 0.4}, -0.2},
          {{45.0, 28.4, 2.7}, std::numbers::pi}};
}

/// Bilinear sample of an 8-bit image at a real column (row fixed).
double sampleRow(const core::ImageU8& img, int row, double col) {
  const int c0 = static_cast<int>(std::floor(col));
  const double a = col - c0;
  return (1.0 - a) * img.at(row, c0) + a * img.at(row, c0 + 1);
}

/// Shi-Tomasi corner count: local maxima of the structure tensor's smaller eigenvalue
/// (5x5 window) above 1% of the image maximum, at least 4 px apart.
int countCorners(const core::ImageU8& img) {
  const int w = img.width, h = img.height;
  std::vector<double> lambda(static_cast<std::size_t>(w * h), 0.0);
  double max_l = 0.0;
  for (int r = 3; r < h - 3; ++r) {
    for (int c = 3; c < w - 3; ++c) {
      double a = 0, b = 0, d = 0;
      for (int i = -2; i <= 2; ++i) {
        for (int j = -2; j <= 2; ++j) {
          const double ix = 0.5 * (img.at(r + i, c + j + 1) - img.at(r + i, c + j - 1));
          const double iy = 0.5 * (img.at(r + i + 1, c + j) - img.at(r + i - 1, c + j));
          a += ix * ix;
          b += ix * iy;
          d += iy * iy;
        }
      }
      const double l = 0.5 * (a + d) - std::sqrt(0.25 * (a - d) * (a - d) + b * b);
      lambda[static_cast<std::size_t>(r * w + c)] = l;
      max_l = std::max(max_l, l);
    }
  }
  int count = 0;
  for (int r = 4; r < h - 4; ++r) {
    for (int c = 4; c < w - 4; ++c) {
      const double l = lambda[static_cast<std::size_t>(r * w + c)];
      if (l < 0.01 * max_l) continue;
      bool is_max = true;
      for (int i = -4; i <= 4 && is_max; ++i) {
        for (int j = -4; j <= 4; ++j) {
          if ((i != 0 || j != 0) && lambda[static_cast<std::size_t>((r + i) * w + c + j)] >= l) {
            is_max = false;
            break;
          }
        }
      }
      count += is_max ? 1 : 0;
    }
  }
  return count;
}

class CameraTest : public ::testing::Test {
 protected:
  World hallway_ = World::loadFile(testing::shippedWorld("hallway"));
  CameraOptions options_;
};

TEST_F(CameraTest, IntrinsicsAndHeader) {
  StereoCamera cam(hallway_, options_, 1);
  core::StereoFrame f;
  cam.render(123, {8.0, 9.6, 1.5}, 0.3, f);
  EXPECT_EQ(f.left.width, 320);
  EXPECT_EQ(f.left.height, 240);
  EXPECT_EQ(f.right.width, 320);
  EXPECT_NEAR(f.fx, 160.0 / std::tan(0.75), 1e-12);
  EXPECT_EQ(f.fy, f.fx);
  EXPECT_EQ(f.cx, 159.5);
  EXPECT_EQ(f.cy, 119.5);
  EXPECT_EQ(f.baseline_m, 0.12);
  EXPECT_EQ(f.header.t_sample_ns, 123);
  // The gimballed left camera: at the vehicle, z along the yaw, x to the right (-y_B), y down.
  const model::CameraPose left = model::StereoRig::leftPose({8.0, 9.6, 1.5}, 0.3);
  EXPECT_EQ(left.p_CinW, Eigen::Vector3d(8.0, 9.6, 1.5));
  EXPECT_NEAR((left.R_CtoW.col(2) - Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((left.R_CtoW.col(0) - Eigen::Vector3d(std::sin(0.3), -std::cos(0.3), 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((left.R_CtoW.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-15);
  EXPECT_NEAR(left.R_CtoW.determinant(), 1.0, 1e-12);
  const std::uint64_t seq0 = f.header.seq;
  cam.render(456, {8.0, 9.6, 1.5}, 0.3, f);
  EXPECT_EQ(f.header.seq, seq0 + 1);
}

TEST_F(CameraTest, DepthMatchesRaycastForEveryPixel) {
  StereoCamera cam(hallway_, options_, 1);
  const model::PinholeIntrinsics& k = cam.rig().intrinsics();
  for (const Pose& pose : hallwayPoses()) {
    SCOPED_TRACE(pose.p.transpose());
    core::StereoFrame f;
    StereoTruth truth;
    cam.render(0, pose.p, pose.yaw, f, &truth);
    ASSERT_EQ(truth.depth.width, 320);
    ASSERT_EQ(truth.disparity.height, 240);
    const model::CameraPose cp = model::StereoRig::leftPose(pose.p, pose.yaw);
    const Eigen::Vector3d axis_W = cp.R_CtoW.col(2);
    int bad = 0;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d ray_C((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const RayHit3D hit = hallway_.raycast3D(cp.p_CinW, cp.R_CtoW * ray_C, 1000.0);
        ASSERT_NE(hit.surface, Surface::kNone);
        const double z = (hit.point_W - cp.p_CinW).dot(axis_W);
        const double depth = truth.depth.at(v, u);
        const double disparity = truth.disparity.at(v, u);
        if (std::abs(depth - z) > 1e-5 * z || std::abs(disparity - 0.12 * k.fx / z) > 1e-5 * disparity) ++bad;
      }
    }
    EXPECT_EQ(bad, 0);
  }
}

TEST_F(CameraTest, PointsProjectToTheirPixelInBothCameras) {
  StereoCamera cam(hallway_, options_, 1);
  const model::StereoRig& rig = cam.rig();
  const model::PinholeIntrinsics& k = rig.intrinsics();
  for (const Pose& pose : hallwayPoses()) {
    const model::CameraPose left = model::StereoRig::leftPose(pose.p, pose.yaw);
    const model::CameraPose right = rig.rightPose(pose.p, pose.yaw);
    EXPECT_NEAR((right.p_CinW - left.p_CinW).norm(), 0.12, 1e-15);
    EXPECT_NEAR((right.p_CinW - left.p_CinW).dot(left.R_CtoW.col(0)), 0.12, 1e-15);  // to the right
    for (double u = 3.25; u < k.width; u += 17.5) {
      for (double v = 2.5; v < k.height; v += 13.0) {
        const Eigen::Vector3d ray_C((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const RayHit3D hit = hallway_.raycast3D(left.p_CinW, left.R_CtoW * ray_C, 1000.0);
        const auto uv = rig.project(left, hit.point_W);
        ASSERT_TRUE(uv.has_value());
        EXPECT_NEAR(uv->x(), u, 1e-9);
        EXPECT_NEAR(uv->y(), v, 1e-9);
        // Rectified pair: same row, shifted left by the disparity b f / z (thesis eq. 2.4).
        const double z = left.toCamera(hit.point_W).z();
        const Eigen::Vector2d uv_r = k.project(right.toCamera(hit.point_W));
        EXPECT_NEAR(uv_r.y(), v, 1e-9);
        EXPECT_NEAR(u - uv_r.x(), rig.disparity(z), 1e-9);
      }
    }
  }
  // Behind the camera, and outside the image.
  const model::CameraPose left = model::StereoRig::leftPose({8.0, 9.6, 1.5}, 0.0);
  EXPECT_FALSE(rig.project(left, {6.0, 9.6, 1.5}).has_value());
  EXPECT_FALSE(rig.project(left, {9.0, 12.0, 1.5}).has_value());
}

TEST_F(CameraTest, RightImageMatchesLeftAtTheTrueDisparity) {
  StereoCamera cam(hallway_, options_, 1);
  for (const Pose& pose : hallwayPoses()) {
    SCOPED_TRACE(pose.p.transpose());
    core::StereoFrame f;
    StereoTruth truth;
    cam.render(0, pose.p, pose.yaw, f, &truth);
    double err_true = 0.0, err_off = 0.0;
    int n = 0;
    for (int v = 1; v < 239; ++v) {
      for (int u = 1; u < 319; ++u) {
        const double d = truth.disparity.at(v, u);
        // Smooth depth around the pixel, and both comparisons inside the right image.
        bool smooth = true;
        for (int du = -1; du <= 1; ++du) smooth &= std::abs(truth.depth.at(v, u + du) - truth.depth.at(v, u)) < 0.02 * truth.depth.at(v, u);
        if (!smooth || u - d - 4.0 < 0.0) continue;
        const double l = f.left.at(v, u);
        err_true += std::abs(l - sampleRow(f.right, v, u - d));
        err_off += std::abs(l - sampleRow(f.right, v, u - d - 3.0));
        ++n;
      }
    }
    ASSERT_GT(n, 40000);
    err_true /= n;
    err_off /= n;
    EXPECT_LT(err_true, 6.0);
    EXPECT_GT(err_off, 2.0 * err_true);
  }
}

TEST_F(CameraTest, ImagesAreTextured) {
  StereoCamera cam(hallway_, options_, 1);
  for (const Pose& pose : hallwayPoses()) {
    SCOPED_TRACE(pose.p.transpose());
    core::StereoFrame f;
    cam.render(0, pose.p, pose.yaw, f);
    for (const core::ImageU8* img : {&f.left, &f.right}) {
      int textured = 0, blocks = 0;
      for (int r = 0; r + 8 <= img->height; r += 8) {
        for (int c = 0; c + 8 <= img->width; c += 8) {
          double s = 0, s2 = 0;
          for (int i = 0; i < 8; ++i) {
            for (int j = 0; j < 8; ++j) {
              const double x = img->at(r + i, c + j);
              s += x;
              s2 += x * x;
            }
          }
          const double var = s2 / 64 - (s / 64) * (s / 64);
          textured += var > 16.0 ? 1 : 0;  // std > 4 grey levels
          ++blocks;
        }
      }
      EXPECT_GT(textured, 0.8 * blocks);
      EXPECT_GT(countCorners(*img), 150);
    }
    EXPECT_NE(f.left.pixels, f.right.pixels);
  }
}

TEST_F(CameraTest, RendersTheBoxWorldAnalytically) {
  const World box = testing::BoxWorld().world();
  StereoCamera cam(box, options_, 1);
  core::StereoFrame f;
  StereoTruth truth;
  cam.render(0, {3.0, 1.0, 1.5}, 0.0, f, &truth);  // facing the x = 4.9 wall
  // Centre row: wall at depth 1.9 m for all columns that see it.
  EXPECT_NEAR(truth.depth.at(120, 160), 1.9, 1e-6);
  EXPECT_NEAR(truth.disparity.at(120, 160), 0.12 * f.fx / 1.9, 1e-4);
  // Bottom row, centre column: the floor at z_C = 1.5 / yn (under the wall's foot).
  const double yn = (239 - f.cy) / f.fy;
  EXPECT_NEAR(truth.depth.at(239, 160), std::min(1.5 / yn, 1.9), 1e-6);
}

TEST_F(CameraTest, PixelNoiseHasTheConfiguredSigma) {
  CameraOptions noisy = options_;
  noisy.pixel_noise_sigma = 4.0;
  StereoCamera clean_cam(hallway_, options_, 1);
  StereoCamera noisy_cam(hallway_, noisy, 1);
  double s = 0, s2 = 0;
  int n = 0;
  for (const Pose& pose : hallwayPoses()) {
    core::StereoFrame a, b;
    clean_cam.render(0, pose.p, pose.yaw, a);
    noisy_cam.render(0, pose.p, pose.yaw, b);
    for (std::size_t i = 0; i < a.left.pixels.size(); ++i) {
      for (const auto& [pa, pb] : {std::pair{&a.left, &b.left}, std::pair{&a.right, &b.right}}) {
        const int x = pa->pixels[i];
        if (x < 20 || x > 235) continue;  // away from clamping
        const double d = static_cast<double>(pb->pixels[i]) - x;
        s += d;
        s2 += d * d;
        ++n;
      }
    }
  }
  const double mean = s / n;
  const double sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(sd, 4.0, 0.2);  // includes the rounding to whole grey levels
}

TEST_F(CameraTest, DeterministicForASeed) {
  CameraOptions noisy = options_;
  noisy.pixel_noise_sigma = 3.0;
  StereoCamera a(hallway_, noisy, 42), b(hallway_, noisy, 42), c(hallway_, noisy, 43);
  core::StereoFrame fa, fb, fc;
  a.render(0, {8, 9.6, 1.5}, 0.1, fa);
  b.render(0, {8, 9.6, 1.5}, 0.1, fb);
  c.render(0, {8, 9.6, 1.5}, 0.1, fc);
  EXPECT_EQ(fa.left.pixels, fb.left.pixels);
  EXPECT_EQ(fa.right.pixels, fb.right.pixels);
  EXPECT_NE(fa.left.pixels, fc.left.pixels);
}

TEST_F(CameraTest, RenderStereoPairEntryPoint) {
  const StereoRender r = renderStereoPair(hallway_, options_, {8.0, 9.6, 1.5}, 0.0);
  EXPECT_EQ(r.frame.left.width, 320);
  EXPECT_EQ(r.truth.depth.width, 320);
  EXPECT_EQ(r.truth.disparity.height, 240);
  const core::ImageU8 d8 = disparityToU8(r.truth.disparity, 64.0);
  EXPECT_EQ(d8.width, 320);
  EXPECT_EQ(d8.at(120, 0), static_cast<std::uint8_t>(std::min(255.0, r.truth.disparity.at(120, 0) * 255.0 / 64.0 + 0.5)));
}

TEST(CameraOptions, FromConfigValidates) {
  const auto ok = core::ConfigNode::parse("camera: {rate_hz: 100, width: 640, height: 480, baseline_m: 0.2}", "m.yaml");
  const CameraOptions o = CameraOptions::fromConfig(ok.child("camera"));
  EXPECT_EQ(o.rate_hz, 100.0);
  EXPECT_EQ(o.geometry.width, 640);
  EXPECT_EQ(o.geometry.baseline_m, 0.2);
  EXPECT_EQ(o.geometry.hfov_rad, 1.5);
  EXPECT_NE(o.describe().find("640x480"), std::string::npos);
  const auto bad = core::ConfigNode::parse("camera: {width: 8}", "m.yaml");
  try {
    (void)CameraOptions::fromConfig(bad.child("camera"));
    ADD_FAILURE();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: camera.width"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)CameraOptions::fromConfig(core::ConfigNode::parse("c: {hfov_rad: 3.5}", "m").child("c")),
               core::ConfigError);
}

}  // namespace
}  // namespace aerobat::sim
