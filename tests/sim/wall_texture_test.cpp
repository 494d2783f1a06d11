// Feature-poor worlds: the wall_texture key (parsing and errors), the patch mask (coverage,
// determinism, explicit patches) and what the stereo renderer makes of it (FAST corners,
// byte-identical renders at F = 1).
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include "aerobat/core/random.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/surface_patch_mask.hpp"
#include "aerobat/sim/wall_texture_options.hpp"
#include "test_worlds.hpp"

namespace aerobat::sim {
namespace {

constexpr int kFastThreshold = 12;  // the front end's default (estimator_options.hpp)

std::string readText(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The shipped hallway YAML with its image made absolute and `extra` appended, in `dir`.
std::filesystem::path hallwayWith(const testing::TempDir& dir, const std::string& extra,
                                  const std::string& name = "w.yaml") {
  std::string text = readText(testing::shippedWorld("hallway"));
  const std::string image = "image: hallway.pgm";
  const auto at = text.find(image);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, image.size(),
               "image: " + std::filesystem::absolute(testing::sourceDir() / "config/worlds/hallway.pgm").string());
  return dir.write(name, text + extra + "\n");
}

std::string loadError(const std::filesystem::path& yaml) {
  try {
    (void)World::loadFile(yaml);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

WallTextureOptions parse(const std::string& yaml) {
  return WallTextureOptions::fromConfig(core::ConfigNode::parse(yaml, "t.yaml").child("wall_texture"));
}

int fastCorners(const core::ImageU8& img) {
  const cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data()));
  std::vector<cv::KeyPoint> kps;
  cv::FAST(m, kps, kFastThreshold, true);
  return static_cast<int>(kps.size());
}

struct Pose {
  Eigen::Vector3d p;
  double yaw;
};

std::vector<Pose> hallwayPoses() {
  return {{{8.0, 9.6, 1.5}, 0.0}, {{27.0, 9.6, 1.5}, 0.5}, {{31.6, 20.0, 1.2}, 2.3}, {{20.0, 10.2, 0.4}, -0.2}};
}

TEST(WallTextureOptions, DefaultsAreTheFullTexture) {
  const WallTextureOptions o = parse("{}");
  EXPECT_TRUE(o.full());
  EXPECT_EQ(o.patch_fraction, 1.0);
  EXPECT_EQ(o.patch_size_m, 0.5);
  EXPECT_EQ(o.seed, 1U);
  EXPECT_TRUE(o.patches.empty());
  EXPECT_EQ(o.describe(), "full texture");
}

TEST(WallTextureOptions, ReadsFractionSizeSeedAndPatches) {
  const WallTextureOptions o = parse("wall_texture: {patch_fraction: 0.1, patch_size_m: 0.8, seed: 7}");
  EXPECT_FALSE(o.full());
  EXPECT_EQ(o.patch_fraction, 0.1);
  EXPECT_EQ(o.patch_size_m, 0.8);
  EXPECT_EQ(o.seed, 7U);
  EXPECT_NE(o.describe().find("10 %"), std::string::npos) << o.describe();
  const WallTextureOptions p = parse("wall_texture: {patches: [[1, 2, 1.5, 0.8], [3, 2, 1, 0.4]]}");
  EXPECT_EQ(p.patch_fraction, 0.0);  // patches alone: only they are textured
  ASSERT_EQ(p.patches.size(), 2U);
  EXPECT_EQ(p.patches[1].center_W, Eigen::Vector3d(3, 2, 1));
  EXPECT_EQ(p.patches[1].size_m, 0.4);
  const WallTextureOptions both = parse("wall_texture: {patch_fraction: 0.05, patches: [[1, 2, 1.5, 0.8]]}");
  EXPECT_EQ(both.patch_fraction, 0.05);
}

TEST(WallTextureOptions, AnOverrideKeepsTheBaseValuesItDoesNotName) {
  const WallTextureOptions base = parse("wall_texture: {patch_fraction: 0.1, patch_size_m: 0.8, seed: 7}");
  const core::ConfigNode root = core::ConfigNode::parse("world_texture: {patch_fraction: 0.3}", "m.yaml");
  const WallTextureOptions o = WallTextureOptions::fromConfig(root.child("world_texture"), base);
  EXPECT_EQ(o.patch_fraction, 0.3);
  EXPECT_EQ(o.patch_size_m, 0.8);
  EXPECT_EQ(o.seed, 7U);
  EXPECT_NO_THROW(root.rejectUnknownKeys());
  const core::ConfigNode with_patches =
      core::ConfigNode::parse("world_texture: {patches: [[1, 2, 1, 0.5]]}", "m.yaml");
  (void)WallTextureOptions::fromConfig(with_patches.child("world_texture"), base);
  EXPECT_NO_THROW(with_patches.rejectUnknownKeys());  // patches is read
}

TEST(WallTextureOptions, RejectsBadValuesNamingFileAndKey) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"wall_texture: {patch_fraction: 0}", "wall_texture.patch_fraction"},
      {"wall_texture: {patch_fraction: 1.5}", "wall_texture.patch_fraction"},
      {"wall_texture: {patch_fraction: -0.1}", "wall_texture.patch_fraction"},
      {"wall_texture: {patch_fraction: lots}", "wall_texture.patch_fraction"},
      {"wall_texture: {patch_size_m: 0}", "wall_texture.patch_size_m"},
      {"wall_texture: {patch_size_m: -1}", "wall_texture.patch_size_m"},
      {"wall_texture: {seed: -1}", "wall_texture.seed"},
      {"wall_texture: {patches: [[1, 2, 3]]}", "wall_texture.patches"},
      {"wall_texture: {patches: [[1, 2, 3, 0]]}", "wall_texture.patches"},
      {"wall_texture: {patches: [[1, 2, x, 1]]}", "wall_texture.patches"},
      {"wall_texture: {patches: 3}", "wall_texture.patches"},
      {"wall_texture: {patch_fration: 0.1}", "wall_texture.patch_fration"},
      {"wall_texture: 0.1", "wall_texture"},
  };
  for (const auto& [yaml, key] : bad) {
    std::string msg;
    try {
      (void)parse(yaml);
    } catch (const core::ConfigError& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find("t.yaml: " + key), std::string::npos) << yaml << " -> " << msg;
  }
}

TEST(WallTextureOptions, WorldLoaderReadsAndChecksTheKey) {
  const testing::TempDir dir;
  const World plain = World::loadFile(testing::shippedWorld("hallway"));
  EXPECT_TRUE(plain.wallTexture().full());
  const World poor = World::loadFile(hallwayWith(dir, "wall_texture: {patch_fraction: 0.1, seed: 3}"));
  EXPECT_EQ(poor.wallTexture().patch_fraction, 0.1);
  EXPECT_EQ(poor.wallTexture().seed, 3U);
  EXPECT_NE(poor.describe().find("feature-poor"), std::string::npos);
  EXPECT_EQ(plain.describe().find("texture"), std::string::npos);  // unchanged printout
  const auto bad = hallwayWith(dir, "wall_texture: {patch_fraction: 2}", "bad.yaml");
  const std::string msg = loadError(bad);
  EXPECT_NE(msg.find(bad.string() + ": wall_texture.patch_fraction"), std::string::npos) << msg;
  const auto outside = hallwayWith(dir, "wall_texture: {patches: [[60, 9, 1.5, 1]]}", "outside.yaml");
  const std::string msg2 = loadError(outside);
  EXPECT_NE(msg2.find("wall_texture.patches: entry 0"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("outside the world"), std::string::npos) << msg2;
  WallTextureOptions o;
  o.patch_fraction = 0.0;
  EXPECT_THROW((void)plain.withWallTexture(o), core::ConfigError);
  o.patch_fraction = 0.2;
  EXPECT_EQ(plain.withWallTexture(o).wallTexture().patch_fraction, 0.2);
}

TEST(SurfacePatchMask, CoversTheFractionOfTheArea) {
  core::Rng rng(42);
  for (const double f : {0.03, 0.1, 0.3, 0.7}) {
    WallTextureOptions o;
    o.patch_fraction = f;
    const SurfacePatchMask mask(o);
    ASSERT_TRUE(mask.active());
    int wall = 0, floor = 0, ceiling = 0;
    constexpr int kSamples = 200'000;
    for (int i = 0; i < kSamples; ++i) {
      const auto face = static_cast<std::int64_t>(rng.uniform(0.0, 200.0));
      const double u = rng.uniform(-100.0, 100.0);
      const Eigen::Vector3d p(rng.uniform(0.0, 100.0), rng.uniform(0.0, 100.0), rng.uniform(0.0, 3.0));
      wall += mask.wallTextured(face, u, p) ? 1 : 0;
      floor += mask.planeTextured(false, p) ? 1 : 0;
      ceiling += mask.planeTextured(true, p) ? 1 : 0;
    }
    EXPECT_NEAR(wall / double(kSamples), f, 0.01) << f;
    EXPECT_NEAR(floor / double(kSamples), f, 0.01) << f;
    EXPECT_NEAR(ceiling / double(kSamples), f, 0.01) << f;
  }
  const SurfacePatchMask full{WallTextureOptions{}};
  EXPECT_FALSE(full.active());
  EXPECT_TRUE(full.wallTextured(3, 1.0, Eigen::Vector3d(1, 2, 1)));
}

TEST(SurfacePatchMask, PatchesAreSquaresFixedBySeed) {
  WallTextureOptions o;
  o.patch_fraction = 0.3;
  o.patch_size_m = 0.5;
  const SurfacePatchMask a(o);
  const SurfacePatchMask same(o);
  o.seed = 2;
  const SurfacePatchMask other(o);
  int differ = 0, cells = 0;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 6; ++j) {
      // Every point of one 0.5 m cell agrees with the cell's centre.
      const double u0 = 0.5 * i + 0.25;
      const double z0 = 0.5 * j + 0.25;
      const bool centre = a.wallTextured(5, u0, Eigen::Vector3d(0, 0, z0));
      for (const double du : {-0.24, 0.0, 0.24}) {
        for (const double dz : {-0.24, 0.24}) {
          EXPECT_EQ(a.wallTextured(5, u0 + du, Eigen::Vector3d(9, 9, z0 + dz)), centre);
        }
      }
      EXPECT_EQ(same.wallTextured(5, u0, Eigen::Vector3d(0, 0, z0)), centre);
      differ += other.wallTextured(5, u0, Eigen::Vector3d(0, 0, z0)) != centre ? 1 : 0;
      ++cells;
    }
  }
  EXPECT_GT(differ, cells / 10);  // another seed, another pattern
}

TEST(SurfacePatchMask, ExplicitPatchesTextureTheirCubeOnly) {
  WallTextureOptions o;
  o.patch_fraction = 0.0;
  o.patches = {{Eigen::Vector3d(15.0, 4.2, 1.5), 0.8}};
  const SurfacePatchMask m(o);
  EXPECT_TRUE(m.wallTextured(1, 0.0, Eigen::Vector3d(15.0, 4.2, 1.5)));
  EXPECT_TRUE(m.wallTextured(1, 0.0, Eigen::Vector3d(15.39, 4.2, 1.89)));
  EXPECT_FALSE(m.wallTextured(1, 0.0, Eigen::Vector3d(15.41, 4.2, 1.5)));
  EXPECT_FALSE(m.wallTextured(1, 0.0, Eigen::Vector3d(15.0, 4.2, 1.91)));
  EXPECT_FALSE(m.planeTextured(false, Eigen::Vector3d(15.0, 4.0, 0.0)));  // the floor below is blank
}

TEST(FeaturePoorRender, FullFractionRendersByteIdenticallyToNoKey) {
  const testing::TempDir dir;
  const World plain = World::loadFile(testing::shippedWorld("hallway"));
  const World keyed = World::loadFile(hallwayWith(dir, "wall_texture: {patch_fraction: 1, patch_size_m: 0.3, seed: 9}"));
  CameraOptions options;
  options.pixel_noise_sigma = 2.0;
  StereoCamera a(plain, options, 5);
  StereoCamera b(keyed, options, 5);
  for (const Pose& q : hallwayPoses()) {
    StereoTruth ta, tb;
    const auto fa = a.render(0, q.p, q.yaw, &ta);
    const auto fb = b.render(0, q.p, q.yaw, &tb);
    EXPECT_EQ(fa->left.pixels, fb->left.pixels);
    EXPECT_EQ(fa->right.pixels, fb->right.pixels);
    EXPECT_EQ(ta.depth.pixels, tb.depth.pixels);
  }
}

TEST(FeaturePoorRender, TenPercentPatchesLeaveFarFewerCorners) {
  const World full = World::loadFile(testing::shippedWorld("hallway"));
  WallTextureOptions o;
  o.patch_fraction = 0.1;
  const World poor = full.withWallTexture(o);
  int corners_full = 0, corners_poor = 0;
  for (const Pose& q : hallwayPoses()) {
    const StereoRender rf = renderStereoPair(full, CameraOptions{}, q.p, q.yaw);
    const StereoRender rp = renderStereoPair(poor, CameraOptions{}, q.p, q.yaw);
    corners_full += fastCorners(rf.frame.left);
    corners_poor += fastCorners(rp.frame.left);
    // Geometry is untouched: the same depth everywhere.
    EXPECT_EQ(rf.truth.depth.pixels, rp.truth.depth.pixels);
  }
  EXPECT_GT(corners_full, 2000);
  EXPECT_LT(corners_poor, corners_full / 4) << corners_poor << " vs " << corners_full;
}

TEST(FeaturePoorRender, BlankSurfacesAreUniform) {
  const World full = World::loadFile(testing::shippedWorld("hallway"));
  WallTextureOptions o;
  o.patch_fraction = 0.1;
  const World poor = full.withWallTexture(o);
  auto flatShare = [](const core::ImageU8& img) {
    int flat = 0, n = 0;
    for (int r = 1; r + 1 < img.height; ++r) {
      for (int c = 1; c + 1 < img.width; ++c) {
        const int v = img.at(r, c);
        flat += (v == img.at(r, c - 1) && v == img.at(r, c + 1) && v == img.at(r - 1, c) && v == img.at(r + 1, c)) ? 1
                                                                                                                    : 0;
        ++n;
      }
    }
    return flat / double(n);
  };
  const Pose q = hallwayPoses()[0];
  EXPECT_GT(flatShare(renderStereoPair(poor, CameraOptions{}, q.p, q.yaw).frame.left), 0.7);
  EXPECT_LT(flatShare(renderStereoPair(full, CameraOptions{}, q.p, q.yaw).frame.left), 0.2);
}

TEST(FeaturePoorRender, OnePatchWorldShowsCornersOnlyAtThePatch) {
  const World w = World::loadFile(testing::shippedWorld("straight_one_patch"));
  ASSERT_FALSE(w.wallTexture().patches.empty());
  // Across the hallway at the patch group (left wall, y = 4.2), then down the blank hallway.
  const int at_patch = fastCorners(renderStereoPair(w, CameraOptions{}, {15.2, 2.0, 1.5}, 1.5708).frame.left);
  const int blank = fastCorners(renderStereoPair(w, CameraOptions{}, {24.0, 2.6, 1.5}, 0.0).frame.left);
  const int behind = fastCorners(renderStereoPair(w, CameraOptions{}, {15.2, 2.6, 1.5}, -1.5708).frame.left);
  EXPECT_GT(at_patch, 100);
  EXPECT_LT(blank, at_patch / 10) << blank << " vs " << at_patch;
  EXPECT_LT(behind, at_patch / 10) << behind << " vs " << at_patch;
}

}  // namespace
}  // namespace aerobat::sim
