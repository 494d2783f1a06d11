#include "aerobat/mapping/octomap_mapper.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "../sim/test_worlds.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/mapping/mapping_options.hpp"
#include "aerobat/sim/lidar_model.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::mapping {
namespace {

using sim::testing::BoxWorld;
using V3 = Eigen::Vector3d;

SliceGeometry geometryOf(const sim::World& w) { return {w.width(), w.height(), w.origin()}; }

/// Cells of the slice that disagree with the true world: an occupied cell that is free in the
/// world or a free cell that is a wall.
int wrongCells(const OccupancyGrid2D& g, const sim::World& w) {
  int wrong = 0;
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const CellState s = g.at(c, r);
      if (s == CellState::kOccupied && !w.cellOccupied(c, r)) ++wrong;
      if (s == CellState::kFree && w.cellOccupied(c, r)) ++wrong;
    }
  }
  return wrong;
}

core::LidarScan handScan(std::vector<float> ranges, double range_max) {
  core::LidarScan s;
  s.angle_min = 0.0;
  s.angle_increment = 0.0;
  s.range_max = range_max;
  s.beam_count = static_cast<int>(ranges.size());
  for (std::size_t k = 0; k < ranges.size(); ++k) s.ranges[k] = ranges[k];
  return s;
}

TEST(OctomapMapper, LidarBeamsCarveFreeSpaceAndMarkTheWallsTheyHit) {
  const BoxWorld box;
  const sim::World world = box.world();
  sim::LidarModel lidar(world, sim::LidarOptions{}, 1);
  const V3 p_S(-0.5, 0.5, 1.5);
  const core::LidarScan scan = lidar.scan(0, p_S, 0.0);
  OctomapMapper mapper;
  const InsertStats st = mapper.insertLidarScan(scan, p_S, 0.0);
  EXPECT_EQ(st.rays, 100);
  EXPECT_EQ(st.hits, 100);  // the box is closed and 5.4 m across: every beam hits
  const OccupancyGrid2D& g = mapper.slice(geometryOf(world));

  // The beams around the heading hit the east wall (ix 59) in row iy 25 (y in [0.5, 0.6)).
  EXPECT_EQ(g.at(59, 25), CellState::kOccupied);
  for (int c = 6; c <= 58; ++c) EXPECT_EQ(g.at(c, 25), CellState::kFree) << "col " << c;
  // The pillar's west face (ix 20) is hit by the beams between -33.7 and -18.4 degrees.
  EXPECT_EQ(g.at(20, 17), CellState::kOccupied);
  EXPECT_EQ(g.at(19, 17), CellState::kFree);
  // Behind the sensor and in the pillar's shadow nothing was seen.
  EXPECT_EQ(g.at(2, 25), CellState::kUnknown);
  EXPECT_EQ(g.at(30, 12), CellState::kUnknown);
  // The end cell of every beam is occupied, and nothing disagrees with the truth.
  for (int k = 0; k < scan.beam_count; ++k) {
    const double a = scan.angle_min + k * scan.angle_increment;
    const Eigen::Vector2d end = p_S.head<2>() + (scan.ranges[static_cast<std::size_t>(k)] + 1e-3) *
                                                    Eigen::Vector2d(std::cos(a), std::sin(a));
    const CellIndex c = g.worldToCell(end);
    EXPECT_EQ(g.at(c), CellState::kOccupied) << "beam " << k;
    EXPECT_TRUE(world.cellOccupied(c.col, c.row)) << "beam " << k;
  }
  EXPECT_EQ(wrongCells(g, world), 0);
  EXPECT_GT(g.count(CellState::kFree), 1000U);
}

TEST(OctomapMapper, MaxRangeBeamsCarveFreeSpaceOnly) {
  OctomapMapper mapper;
  const V3 p(0.05, 0.05, 1.5);
  // Three beams at range_max along +x, +y and NaN (no return) along -x.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const core::LidarScan s = [&] {
    core::LidarScan scan = handScan({2.0F, 2.0F, nan}, 2.0);
    scan.angle_increment = std::numbers::pi / 2.0;  // beams at 0, 90, 180 degrees
    return scan;
  }();
  const InsertStats st = mapper.insertLidarScan(s, p, 0.0);
  EXPECT_EQ(st.hits, 0);
  EXPECT_EQ(st.occupied_updates, 0);
  EXPECT_GT(st.free_updates, 50);
  const SliceGeometry geo{60, 60, {-3.0, -3.0}};
  const OccupancyGrid2D& g = mapper.slice(geo);
  EXPECT_EQ(g.count(CellState::kOccupied), 0U);
  // Free up to the last voxel before 2 m along each beam, unknown beyond.
  EXPECT_EQ(g.at(g.worldToCell({1.95, 0.05})), CellState::kFree);
  EXPECT_EQ(g.at(g.worldToCell({2.15, 0.05})), CellState::kUnknown);
  EXPECT_EQ(g.at(g.worldToCell({0.05, 1.95})), CellState::kFree);
  EXPECT_EQ(g.at(g.worldToCell({-1.85, 0.05})), CellState::kFree);
  EXPECT_EQ(g.at(g.worldToCell({-1.0, -1.0})), CellState::kUnknown);

  // The same beam shorter than range_max ends on an obstacle.
  OctomapMapper hit;
  (void)hit.insertLidarScan(handScan({1.5F}, 2.0), p, 0.0);
  const OccupancyGrid2D& h = hit.slice(geo);
  EXPECT_EQ(h.count(CellState::kOccupied), 1U);
  EXPECT_EQ(h.at(h.worldToCell({1.55, 0.05})), CellState::kOccupied);
  EXPECT_EQ(h.at(h.worldToCell({1.45, 0.05})), CellState::kFree);
}

TEST(OctomapMapper, LogOddsFollowEquation25WithClamping) {
  OctomapMapperOptions o;
  o.hit_prob = 0.7;
  o.miss_prob = 0.4;
  o.clamp_max = 0.95;
  OctomapMapper mapper(o);
  const V3 origin(0.05, 0.05, 1.5);
  const std::vector<V3> hit = {{1.05, 0.05, 1.5}};
  (void)mapper.insertRays(origin, hit, {});
  EXPECT_NEAR(*mapper.probabilityAt({1.05, 0.05, 1.5}), 0.7, 1e-5);
  EXPECT_NEAR(*mapper.probabilityAt({0.55, 0.05, 1.5}), 0.4, 1e-5);
  EXPECT_FALSE(mapper.probabilityAt({2.05, 0.05, 1.5}).has_value());
  // A ray through the former endpoint: L = logit(0.7) + logit(0.4) (eq. 2.5).
  const std::vector<V3> beyond = {{1.55, 0.05, 1.5}};
  (void)mapper.insertRays(origin, {}, beyond);
  const auto logit = [](double p) { return std::log(p / (1.0 - p)); };
  const double l = logit(0.7) + logit(0.4);
  EXPECT_NEAR(*mapper.probabilityAt({1.05, 0.05, 1.5}), 1.0 / (1.0 + std::exp(-l)), 1e-5);
  EXPECT_TRUE(*mapper.occupiedAt({1.05, 0.05, 1.5}));
  // Many hits saturate at the clamp.
  for (int i = 0; i < 30; ++i) (void)mapper.insertRays(origin, hit, {});
  EXPECT_NEAR(*mapper.probabilityAt({1.05, 0.05, 1.5}), 0.95, 1e-4);
}

TEST(OctomapMapper, OneScanUpdatesEachVoxelOnceAndHitsWin) {
  OctomapMapper mapper;
  const V3 origin(0.05, 0.05, 1.5);
  // Two rays share their first voxels; the second ends where the first passes through.
  const std::vector<V3> hits = {{0.55, 0.05, 1.5}, {1.05, 0.05, 1.5}};
  const InsertStats st = mapper.insertRays(origin, hits, {});
  EXPECT_EQ(st.occupied_updates, 2);
  EXPECT_EQ(st.free_updates, 9);  // voxels 0..9 minus the endpoint at 5
  EXPECT_NEAR(*mapper.probabilityAt({0.55, 0.05, 1.5}), 0.7, 1e-5);  // one hit, no miss
  EXPECT_NEAR(*mapper.probabilityAt({0.25, 0.05, 1.5}), 0.4, 1e-5);  // one miss, not two
}

TEST(OctomapMapper, IncrementalSliceEqualsAFullRebuild) {
  const sim::World world = sim::World::loadFile(sim::testing::shippedWorld("hallway"));
  sim::LidarModel lidar(world, sim::LidarOptions{}, 7);
  OctomapMapper incremental;
  OctomapMapper batch;
  const SliceGeometry geo = geometryOf(world);
  (void)incremental.slice(geo);  // first slice: full build of an empty map
  std::size_t max_updated = 0;
  for (int i = 0; i < 60; ++i) {
    const V3 p(8.0 + 0.25 * i, 9.6 + 0.3 * std::sin(0.2 * i), 1.5);
    const double yaw = 0.3 * std::sin(0.1 * i);
    const core::LidarScan s = lidar.scan(0, p, yaw);
    (void)incremental.insertLidarScan(s, p, yaw);
    (void)batch.insertLidarScan(s, p, yaw);
    if (i % 3 == 0) {
      (void)incremental.slice(geo);
      max_updated = std::max(max_updated, incremental.lastSliceCellsUpdated());
    }
  }
  const OccupancyGrid2D& a = incremental.slice(geo);
  const OccupancyGrid2D& b = batch.slice(geo);
  ASSERT_EQ(a.cells().size(), b.cells().size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.cells().size(); ++i) differ += a.cells()[i] != b.cells()[i] ? 1 : 0;
  EXPECT_EQ(differ, 0U);
  EXPECT_GT(a.count(CellState::kOccupied), 200U);
  // The batch mapper built its slice from the leaves; the incremental one touched few cells.
  EXPECT_EQ(batch.lastSliceCellsUpdated(), b.cells().size());
  EXPECT_LT(max_updated, b.cells().size() / 20);
  EXPECT_EQ(wrongCells(a, world), 0);
}

TEST(OctomapMapper, FlatteningPutsScansFromAnyHeightOnTheMapPlane) {
  const BoxWorld box;
  const sim::World world = box.world();
  sim::LidarModel lidar(world, sim::LidarOptions{}, 1);
  OctomapMapper flat;  // default: flatten to z = 1.5
  (void)flat.insertLidarScan(lidar.scan(0, V3(-0.5, 0.5, 1.1), 0.0), V3(-0.5, 0.5, 1.1), 0.0);
  (void)flat.insertLidarScan(lidar.scan(0, V3(-0.5, 0.5, 1.9), 0.0), V3(-0.5, 0.5, 1.9), 0.0);
  EXPECT_TRUE(*flat.occupiedAt({4.95, 0.55, 1.5}));
  EXPECT_FALSE(flat.occupiedAt({4.95, 0.55, 1.1}).has_value());
  EXPECT_EQ(flat.slice(geometryOf(world)).at(59, 25), CellState::kOccupied);

  OctomapMapperOptions o;
  o.flatten = false;
  OctomapMapper map3d(o);
  (void)map3d.insertLidarScan(lidar.scan(0, V3(-0.5, 0.5, 1.0), 0.0), V3(-0.5, 0.5, 1.0), 0.0);
  EXPECT_TRUE(*map3d.occupiedAt({4.95, 0.55, 1.05}));
  // The slice band at 1.5 +- 0.2 m holds nothing of a scan at 1.0 m; one at 1.0 m does.
  EXPECT_EQ(map3d.slice(geometryOf(world)).count(CellState::kUnknown), static_cast<std::size_t>(60 * 40));
  EXPECT_EQ(map3d.slice(geometryOf(world), 1.0).at(59, 25), CellState::kOccupied);
}

TEST(OctomapMapper, WritesABinaryTreeOctovisCanRead) {
  const BoxWorld box;
  const sim::World world = box.world();
  sim::LidarModel lidar(world, sim::LidarOptions{}, 1);
  OctomapMapper mapper;
  (void)mapper.insertLidarScan(lidar.scan(0, V3(-0.5, 0.5, 1.5), 0.0), V3(-0.5, 0.5, 1.5), 0.0);
  const sim::testing::TempDir dir;
  const auto path = dir.path() / "map.bt";
  ASSERT_TRUE(mapper.writeBinary(path));
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path.string()));
  EXPECT_DOUBLE_EQ(back.getResolution(), 0.1);
  const octomap::OcTreeNode* wall = back.search(4.95, 0.55, 1.55);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(back.isNodeOccupied(wall));
  EXPECT_GT(back.getNumLeafNodes(), 100U);
  // Writing did not change the mapper's probabilities (writeBinaryConst).
  EXPECT_NEAR(*mapper.probabilityAt({4.95, 0.55, 1.5}), 0.7, 1e-5);
  EXPECT_FALSE(mapper.writeBinary(dir.path() / "missing_dir" / "map.bt"));
}

TEST(OctomapMapper, RejectsBadOptions) {
  OctomapMapperOptions o;
  o.hit_prob = 0.4;
  EXPECT_THROW(OctomapMapper{o}, std::invalid_argument);
  o = {};
  o.clamp_max = 0.3;
  EXPECT_THROW(OctomapMapper{o}, std::invalid_argument);
}

// --- MappingOptions (the `mapping:` block) ---

std::string errorFor(const std::string& yaml) {
  const auto root = core::ConfigNode::parse(yaml, "m.yaml");
  try {
    (void)MappingOptions::fromConfig(root.child("mapping"));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MappingOptions, ReadsItsKeys) {
  const auto root = core::ConfigNode::parse(R"(
mapping:
  resolution_m: 0.05
  hit_prob: 0.8
  miss_prob: 0.3
  clamp_min: 0.2
  clamp_max: 0.9
  flatten: false
  plane_z_m: 1.2
  slice_half_height_m: 0.25
  voxel_leaf_m: 0.2
  stereo_matcher: sgbm
  num_disparities: 48
  block_size: 5
  stereo_pixel_step: 2
  stereo_max_depth_m: 5
  frontier_min_cells: 7
)", "mission.yaml");
  const MappingOptions o = MappingOptions::fromConfig(root.child("mapping"));
  EXPECT_DOUBLE_EQ(o.octomap.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(o.octomap.hit_prob, 0.8);
  EXPECT_DOUBLE_EQ(o.octomap.miss_prob, 0.3);
  EXPECT_DOUBLE_EQ(o.octomap.clamp_min, 0.2);
  EXPECT_DOUBLE_EQ(o.octomap.clamp_max, 0.9);
  EXPECT_FALSE(o.octomap.flatten);
  EXPECT_DOUBLE_EQ(o.octomap.plane_z_m, 1.2);
  EXPECT_DOUBLE_EQ(o.octomap.slice_half_height_m, 0.25);
  EXPECT_DOUBLE_EQ(o.stereo.slice_half_height_m, 0.25);
  EXPECT_DOUBLE_EQ(o.stereo.voxel_leaf_m, 0.2);
  EXPECT_EQ(o.stereo.matcher, StereoMatcher::kSemiGlobal);
  EXPECT_EQ(o.stereo.num_disparities, 48);
  EXPECT_EQ(o.stereo.block_size, 5);
  EXPECT_EQ(o.stereo.pixel_step, 2);
  EXPECT_DOUBLE_EQ(o.stereo.max_depth_m, 5.0);
  EXPECT_EQ(o.frontier.min_cells, 7);
  EXPECT_NO_THROW(root.rejectUnknownKeys());
  EXPECT_NE(o.describe().find("matcher sgbm"), std::string::npos);
  // Defaults: the thesis' 0.3 m leaves and 0.4 m slice, OctoMap's sensor model, bm.
  const MappingOptions d;
  EXPECT_DOUBLE_EQ(d.stereo.voxel_leaf_m, 0.3);
  EXPECT_DOUBLE_EQ(2.0 * d.stereo.slice_half_height_m, 0.4);
  EXPECT_DOUBLE_EQ(d.octomap.hit_prob, 0.7);
  EXPECT_EQ(d.stereo.matcher, StereoMatcher::kBlockMatching);
}

TEST(MappingOptions, BadValuesNameFileKeyAndAllowedValues) {
  EXPECT_NE(errorFor("mapping: {stereo_matcher: census}")
                .find("m.yaml: mapping.stereo_matcher: 'census' is not allowed (allowed: bm, sgbm)"),
            std::string::npos);
  EXPECT_NE(errorFor("mapping: {num_disparities: 40}").find("mapping.num_disparities: must be a multiple of 16"),
            std::string::npos);
  EXPECT_NE(errorFor("mapping: {block_size: 10}").find("mapping.block_size: must be odd"), std::string::npos);
  EXPECT_NE(errorFor("mapping: {hit_prob: 0.3}").find("mapping.hit_prob"), std::string::npos);
  EXPECT_NE(errorFor("mapping: {resolution_m: fine}").find("mapping.resolution_m: 'fine' is not a number"),
            std::string::npos);
  EXPECT_NE(errorFor("mapping: {stereo_min_depth_m: 3, stereo_max_depth_m: 2}").find("mapping.stereo_max_depth_m"),
            std::string::npos);
  EXPECT_NE(errorFor("mapping: {frontier_min_cells: 0}").find("mapping.frontier_min_cells"), std::string::npos);
  EXPECT_EQ(errorFor("mapping: {}"), "");
}

}  // namespace
}  // namespace aerobat::mapping
