#include "aerobat/mapping/stereo_reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "../sim/test_worlds.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"
#include "aerobat/model/camera_rig.hpp"
#include "aerobat/sim/stereo_camera.hpp"

namespace aerobat::mapping {
namespace {

struct Pose {
  Eigen::Vector3d p;
  double yaw;
};

/// Hallway poses: the start, short of the first corner looking into it, facing walls
/// obliquely, slightly low and high, and flying back.
/// The rendered frame's left camera pose (frames carry none: the caller knows where it rendered).
model::CameraPose leftCam(const Eigen::Vector3d& p, double yaw) { return model::StereoRig::leftPose(p, yaw); }

std::vector<Pose> hallwayPoses() {
  return {{{8.0, 9.6, 1.5}, 0.0},   {{27.0, 9.6, 1.5}, 0.5},  {{31.6, 20.0, 1.4}, 2.3},
          {{20.0, 10.2, 1.6}, -0.2}, {{45.0, 28.4, 1.5}, 3.14159}, {{29.0, 9.6, 1.5}, 0.9}};
}

/// A closed rectangular room of w × h cells of 0.1 m at the origin, walls one cell thick.
sim::World room(int w, int h) {
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(w * h), 0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (c == 0 || r == 0 || c == w - 1 || r == h - 1) occ[static_cast<std::size_t>(r * w + c)] = 1;
    }
  }
  return sim::World::fromOccupancy(w, h, 0.1, Eigen::Vector2d::Zero(), std::move(occ), 3.0, {}, "room");
}

/// Is a true wall cell within `k` cells (Chebyshev) of (c, r)?
bool nearWall(const sim::World& w, int c, int r, int k) {
  for (int dr = -k; dr <= k; ++dr) {
    for (int dc = -k; dc <= k; ++dc) {
      if (w.cellOccupied(c + dc, r + dr)) return true;
    }
  }
  return false;
}

struct MapCheck {
  int occupied = 0;
  int occupied_off_wall = 0;  ///< occupied cells more than one voxel from any true wall cell
  int free = 0;
  int free_in_wall = 0;       ///< free cells that are true wall cells
};

MapCheck check(const OccupancyGrid2D& g, const sim::World& w) {
  MapCheck m;
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      if (g.at(c, r) == CellState::kOccupied) {
        ++m.occupied;
        if (!nearWall(w, c, r, 1)) ++m.occupied_off_wall;
      } else if (g.at(c, r) == CellState::kFree) {
        ++m.free;
        if (w.cellOccupied(c, r)) ++m.free_in_wall;
      }
    }
  }
  return m;
}

SliceGeometry geometryOf(const sim::World& w) { return {w.width(), w.height(), w.origin()}; }

/// Disparity accuracy over the matched rows, pixels whose true disparity is > 1 px (< 20 m).
struct DisparityCheck {
  double valid_fraction = 0.0;
  double median_error_px = 0.0;
  double bad_fraction = 0.0;  ///< of the valid ones, error > 1 px
};

DisparityCheck disparityAccuracy(StereoMatcher matcher, int block_size) {
  const sim::World world = sim::World::loadFile(sim::testing::shippedWorld("hallway"));
  sim::StereoCamera cam(world, sim::CameraOptions{}, 3);
  StereoReconstructionOptions o;
  o.matcher = matcher;
  o.block_size = block_size;
  StereoReconstruction rec(o);
  std::vector<double> errors;
  long total = 0;
  long bad = 0;
  for (const Pose& pose : hallwayPoses()) {
    sim::StereoTruth truth;
    const auto frame = cam.render(0, pose.p, pose.yaw, &truth);
    DisparityImage d;
    EXPECT_TRUE(rec.computeDisparity(*frame, leftCam(pose.p, pose.yaw).R_CtoW, d));
    for (int r = d.row_first; r < d.row_last; ++r) {
      for (int c = o.num_disparities; c < d.width; ++c) {  // the left columns have no match
        const float td = truth.disparity.at(r, c);
        if (!(td > 1.0F)) continue;
        ++total;
        if (d.at(r, c) < 0.0F) continue;
        errors.push_back(std::abs(d.at(r, c) - td));
        bad += errors.back() > 1.0 ? 1 : 0;
      }
    }
  }
  DisparityCheck out;
  if (errors.empty()) return out;
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2), errors.end());
  out.valid_fraction = static_cast<double>(errors.size()) / static_cast<double>(total);
  out.median_error_px = errors[errors.size() / 2];
  out.bad_fraction = static_cast<double>(bad) / static_cast<double>(errors.size());
  return out;
}

TEST(StereoReconstruction, BlockMatchingDisparityMatchesTheRenderedTruth) {
  const DisparityCheck bm = disparityAccuracy(StereoMatcher::kBlockMatching, 11);
  EXPECT_GT(bm.valid_fraction, 0.8);
  EXPECT_LT(bm.median_error_px, 0.15);
  EXPECT_LT(bm.bad_fraction, 0.01);
}

TEST(StereoReconstruction, SemiGlobalDisparityIsDenserAndAlsoAccurate) {
  const DisparityCheck sgbm = disparityAccuracy(StereoMatcher::kSemiGlobal, 5);
  EXPECT_GT(sgbm.valid_fraction, 0.95);
  EXPECT_LT(sgbm.median_error_px, 0.25);
  EXPECT_LT(sgbm.bad_fraction, 0.01);
}

TEST(StereoReconstruction, FrameOfAWallGivesOccupiedCellsOnTheWall) {
  const sim::World world = room(100, 60);  // 10 m × 6 m; east wall cells ix 99 (x in [9.9, 10))
  sim::StereoCamera cam(world, sim::CameraOptions{}, 5);
  const auto frame = cam.render(0, {7.0, 3.0, 1.5}, 0.0);
  const model::CameraPose c = leftCam({7.0, 3.0, 1.5}, 0.0);
  StereoReconstruction rec;
  StereoCloud cloud;
  ASSERT_TRUE(rec.process(*frame, c.R_CtoW, c.p_CinW, cloud));
  EXPECT_GT(cloud.stats.valid_disparities, cloud.stats.in_slice);
  EXPECT_GT(cloud.stats.in_slice, cloud.stats.hits);
  EXPECT_LT(cloud.stats.matched_rows, frame->left.height);  // only the rows that can see the slice
  for (const Eigen::Vector3d& h : cloud.hits_W) EXPECT_DOUBLE_EQ(h.z(), 1.5);  // projected to the flight plane

  OctomapMapper mapper;
  (void)mapper.insertStereoCloud(cloud);
  const OccupancyGrid2D& g = mapper.slice(geometryOf(world));
  const MapCheck m = check(g, world);
  EXPECT_EQ(m.occupied_off_wall, 0);
  EXPECT_EQ(m.free_in_wall, 0);
  int on_east_wall = 0;
  for (int r = 0; r < g.height(); ++r) on_east_wall += g.at(98, r) == CellState::kOccupied || g.at(99, r) == CellState::kOccupied;
  EXPECT_GE(on_east_wall, 10);  // the 5.8 m wall at 2.9 m, one point per 0.3 m leaf
  EXPECT_GT(m.free, 300);
  // The wall is seen where it is: every hit within one voxel of the face at x = 9.9 or the side walls.
  for (const Eigen::Vector3d& h : cloud.hits_W) {
    const double to_wall = std::min({std::abs(h.x() - 9.9), std::abs(h.y() - 0.1), std::abs(h.y() - 5.9)});
    EXPECT_LT(to_wall, 0.1) << h.transpose();
  }
}

TEST(StereoReconstruction, HallwayFramesMapTheWallsAndLittleElse) {
  const sim::World world = sim::World::loadFile(sim::testing::shippedWorld("hallway"));
  sim::StereoCamera cam(world, sim::CameraOptions{}, 3);
  StereoReconstruction rec;
  MapCheck total;
  for (const Pose& pose : hallwayPoses()) {
    const auto frame = cam.render(0, pose.p, pose.yaw);
    const model::CameraPose c = leftCam(pose.p, pose.yaw);
    StereoCloud cloud;
    ASSERT_TRUE(rec.process(*frame, c.R_CtoW, c.p_CinW, cloud));
    OctomapMapper mapper;
    (void)mapper.insertStereoCloud(cloud);
    const MapCheck m = check(mapper.slice(geometryOf(world)), world);
    EXPECT_GT(m.occupied, 5);
    total.occupied += m.occupied;
    total.occupied_off_wall += m.occupied_off_wall;
    total.free += m.free;
    total.free_in_wall += m.free_in_wall;
  }
  EXPECT_LE(total.occupied_off_wall, total.occupied / 50);  // ≤ 2 % more than a voxel off a wall
  EXPECT_LE(total.free_in_wall, total.free / 1000);         // walls are (almost) never carved away
}

TEST(StereoReconstruction, UsesThePoseItIsGiven) {
  const sim::World world = room(100, 60);
  sim::StereoCamera cam(world, sim::CameraOptions{}, 5);
  const auto frame = cam.render(0, {7.0, 3.0, 1.5}, 0.0);
  const model::CameraPose c = leftCam({7.0, 3.0, 1.5}, 0.0);
  StereoReconstruction rec;
  StereoCloud truth_pose;
  StereoCloud shifted;
  ASSERT_TRUE(rec.process(*frame, c.R_CtoW, c.p_CinW, truth_pose));
  const Eigen::Vector3d offset(0.0, 0.5, 0.2);  // e.g. an estimate 0.5 m off to the left, 0.2 m high
  ASSERT_TRUE(rec.process(*frame, c.R_CtoW, c.p_CinW + offset, shifted));
  EXPECT_LT((shifted.origin_W - truth_pose.origin_W - offset).norm(), 1e-12);
  ASSERT_FALSE(truth_pose.hits_W.empty());
  ASSERT_FALSE(shifted.hits_W.empty());
  const auto mean = [](const std::vector<Eigen::Vector3d>& v) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : v) m += p;
    return Eigen::Vector3d(m / static_cast<double>(v.size()));
  };
  // The voxel grid regroups the shifted points (leaf boundaries stay put), so the clouds'
  // means agree with the offset to a fraction of a leaf.
  EXPECT_LT((mean(shifted.hits_W) - mean(truth_pose.hits_W) - offset).norm(), 0.1);
}

TEST(StereoReconstruction, FarWallsOnlyCarveFreeSpace) {
  const sim::World world = room(300, 40);  // 30 m × 4 m corridor
  sim::StereoCamera cam(world, sim::CameraOptions{}, 5);
  const auto frame = cam.render(0, {2.0, 2.0, 1.5}, 0.0);
  const model::CameraPose c = leftCam({2.0, 2.0, 1.5}, 0.0);
  StereoReconstruction rec;  // max depth 5 m
  StereoCloud cloud;
  ASSERT_TRUE(rec.process(*frame, c.R_CtoW, c.p_CinW, cloud));
  EXPECT_GT(cloud.stats.free_rays, 0);
  OctomapMapper mapper;
  (void)mapper.insertStereoCloud(cloud);
  const OccupancyGrid2D& g = mapper.slice(geometryOf(world));
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      if (g.at(c, r) != CellState::kOccupied) continue;
      EXPECT_LT(g.cellCenter(c, r).x(), 2.0 + 5.0 + 0.3) << "occupied beyond max depth at " << c << "," << r;
    }
  }
  // Free space reaches towards max depth down the corridor, nothing beyond it.
  EXPECT_EQ(g.at(g.worldToCell({6.0, 2.0})), CellState::kFree);
  EXPECT_EQ(g.at(g.worldToCell({8.0, 2.0})), CellState::kUnknown);
}

TEST(StereoReconstruction, RawCloudKeepsEveryValidDisparity) {
  const sim::World world = room(100, 60);
  sim::StereoCamera cam(world, sim::CameraOptions{}, 5);
  const auto frame = cam.render(0, {7.0, 3.0, 1.5}, 0.0);
  const model::CameraPose c = leftCam({7.0, 3.0, 1.5}, 0.0);
  StereoReconstruction rec;
  StereoCloud cloud;
  ASSERT_TRUE(rec.process(*frame, c.R_CtoW, c.p_CinW, cloud));
  std::vector<Eigen::Vector3f> raw;
  ASSERT_TRUE(rec.rawCloud(*frame, c.R_CtoW, c.p_CinW, raw));
  EXPECT_EQ(static_cast<int>(raw.size()), cloud.stats.valid_disparities);
  EXPECT_GT(raw.size(), 50 * cloud.hits_W.size());
}

TEST(StereoReconstruction, RowBandFollowsTheCameraPitch) {
  const sim::World world = room(100, 60);
  sim::StereoCamera cam(world, sim::CameraOptions{}, 5);
  const auto frame = cam.render(0, {7.0, 3.0, 1.5}, 0.0);
  const model::CameraPose c = leftCam({7.0, 3.0, 1.5}, 0.0);
  StereoReconstruction rec;
  DisparityImage level;
  ASSERT_TRUE(rec.computeDisparity(*frame, c.R_CtoW, level));
  // Level camera: the band is centred on the horizon row cy.
  EXPECT_NEAR(0.5 * (level.row_first + level.row_last - 1), frame->cy, 1.0);
  // Pitched up by 0.2 rad (an estimate with some pitch): the horizon moves down the image by
  // fy tan(0.2) rows, and so does the band.
  const double pitch = 0.2;
  const Eigen::Matrix3d R_up = c.R_CtoW * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
  DisparityImage up;
  ASSERT_TRUE(rec.computeDisparity(*frame, R_up, up));
  const double shift = 0.5 * (up.row_first + up.row_last) - 0.5 * (level.row_first + level.row_last);
  EXPECT_NEAR(shift, frame->fy * std::tan(pitch), 6.0);
  // Rows outside the band are not matched.
  EXPECT_LT(up.at(0, 160), 0.0F);
}

TEST(StereoReconstruction, RejectsUnusableFramesAndBadOptions) {
  StereoReconstruction rec;
  core::StereoFrame empty;
  StereoCloud cloud;
  EXPECT_FALSE(rec.process(empty, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), cloud));
  EXPECT_TRUE(cloud.hits_W.empty());
  StereoReconstructionOptions o;
  o.num_disparities = 40;
  EXPECT_THROW(StereoReconstruction{o}, std::invalid_argument);
  o = {};
  o.block_size = 4;
  EXPECT_THROW(StereoReconstruction{o}, std::invalid_argument);
}

}  // namespace
}  // namespace aerobat::mapping
