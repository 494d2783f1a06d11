#include "aerobat/sim/lidar_model.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "aerobat/core/random.hpp"
#include "test_worlds.hpp"

namespace aerobat::sim {
namespace {

using testing::BoxWorld;

TEST(LidarModel, DefaultsFollowTheThesis) {
  const LidarOptions o;
  EXPECT_EQ(o.beams, 100);
  EXPECT_DOUBLE_EQ(o.fov_rad, std::numbers::pi / 3.0);
  EXPECT_EQ(o.range_m, 10.0);
  EXPECT_EQ(o.rate_hz, 100.0);
}

TEST(LidarModel, RangesEqualAnalyticDistancesInTheBoxWorld) {
  const BoxWorld box;
  const World world = box.world();
  LidarModel lidar(world, LidarOptions{}, 1);
  core::Rng rng(3);
  int poses = 0;
  while (poses < 200) {
    const Eigen::Vector3d p(rng.uniform(-0.8, 4.8), rng.uniform(-1.8, 1.8), rng.uniform(0.2, 2.8));
    if (!box.isFree(p.head<2>())) continue;
    ++poses;
    const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const core::LidarScan scan = lidar.scan(1000, p, yaw);
    ASSERT_EQ(scan.beam_count, 100);
    EXPECT_DOUBLE_EQ(scan.angle_min, -std::numbers::pi / 6.0);
    EXPECT_NEAR(scan.angle_min + 99 * scan.angle_increment, std::numbers::pi / 6.0, 1e-15);
    EXPECT_EQ(scan.range_max, 10.0);
    EXPECT_EQ(scan.header.t_sample_ns, 1000);
    for (int k = 0; k < 100; ++k) {
      const double a = yaw + scan.angle_min + k * scan.angle_increment;
      const double expected = std::min(box.rayDistance(p.head<2>(), {std::cos(a), std::sin(a)}), 10.0);
      // Ranges are floats: 1e-6 relative is their precision.
      ASSERT_NEAR(scan.ranges[static_cast<std::size_t>(k)], expected, 1e-6 * expected) << "beam " << k;
    }
  }
}

TEST(LidarModel, BeamsThatHitNothingReadRangeMax) {
  // A 30 m corridor: looking down it, the centre beams see nothing within 10 m.
  std::vector<std::uint8_t> occ(300 * 30, 1);
  for (int iy = 1; iy < 29; ++iy) {
    for (int ix = 1; ix < 299; ++ix) occ[static_cast<std::size_t>(iy * 300 + ix)] = 0;
  }
  const World world = World::fromOccupancy(300, 30, 0.1, {0, 0}, occ, 3.0);
  LidarModel lidar(world, LidarOptions{}, 1);
  const core::LidarScan scan = lidar.scan(0, {2.0, 1.5, 1.5}, 0.0);
  int misses = 0;
  for (int k = 0; k < scan.beam_count; ++k) {
    const double a = scan.angle_min + k * scan.angle_increment;
    // Side walls at y = 0.1 and 2.9: 1.4 m either side.
    const double expected = std::min(1.4 / std::abs(std::sin(a)), 10.0);
    EXPECT_NEAR(scan.ranges[static_cast<std::size_t>(k)], expected, 1e-6 * expected);
    misses += scan.ranges[static_cast<std::size_t>(k)] == 10.0F ? 1 : 0;
  }
  EXPECT_GT(misses, 10);
  for (int k = scan.beam_count; k < core::LidarScan::kMaxBeams; ++k) EXPECT_EQ(scan.ranges[static_cast<std::size_t>(k)], 0.0F);
}

TEST(LidarModel, RangeNoiseHasTheConfiguredSigma) {
  const BoxWorld box;
  const World world = box.world();
  LidarOptions o;
  o.range_noise_sigma = 0.05;
  LidarModel lidar(world, o, 9);
  const Eigen::Vector3d p(3.0, 1.0, 1.5);
  double s = 0, s2 = 0;
  int n = 0;
  for (int i = 0; i < 200; ++i) {
    const core::LidarScan scan = lidar.scan(i, p, 0.0);
    for (int k = 0; k < scan.beam_count; ++k) {
      const double a = scan.angle_min + k * scan.angle_increment;
      const double e = scan.ranges[static_cast<std::size_t>(k)] - box.rayDistance(p.head<2>(), {std::cos(a), std::sin(a)});
      s += e;
      s2 += e * e;
      ++n;
    }
  }
  const double mean = s / n;
  const double sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.03);
}

TEST(LidarModel, DeterministicForASeedAndCountsScans) {
  const World world = BoxWorld().world();
  LidarOptions o;
  o.range_noise_sigma = 0.02;
  LidarModel a(world, o, 5), b(world, o, 5), c(world, o, 6);
  const core::LidarScan sa = a.scan(0, {3, 1, 1.5}, 0.2);
  const core::LidarScan sb = b.scan(0, {3, 1, 1.5}, 0.2);
  const core::LidarScan sc = c.scan(0, {3, 1, 1.5}, 0.2);
  EXPECT_EQ(sa.ranges, sb.ranges);
  EXPECT_NE(sa.ranges, sc.ranges);
  EXPECT_EQ(a.scan(1, {3, 1, 1.5}, 0.2).header.seq, sa.header.seq + 1);
}

TEST(LidarOptions, FromConfigValidates) {
  const auto cfg = core::ConfigNode::parse("lidar: {rate_hz: 50, beams: 181, fov_rad: 3.14, range_m: 30}", "m.yaml");
  const LidarOptions o = LidarOptions::fromConfig(cfg.child("lidar"));
  EXPECT_EQ(o.beams, 181);
  EXPECT_EQ(o.range_m, 30.0);
  EXPECT_EQ(o.rate_hz, 50.0);
  EXPECT_NE(o.describe().find("181 beams"), std::string::npos);
  try {
    (void)LidarOptions::fromConfig(core::ConfigNode::parse("lidar: {beams: 300}", "m.yaml").child("lidar"));
    ADD_FAILURE();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: lidar.beams"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)LidarOptions::fromConfig(core::ConfigNode::parse("l: {range_m: -1}", "m").child("l")),
               core::ConfigError);
}

}  // namespace
}  // namespace aerobat::sim
