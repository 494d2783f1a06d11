#include "aerobat/mapping/map_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "../sim/test_worlds.hpp"
#include "aerobat/apps/sim_true_world.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"

namespace aerobat::mapping {
namespace {

using V3 = Eigen::Vector3d;

/// An L corridor: 3 m wide along x (y in [1, 4]) from x = 1 to 11, then up along y
/// (x in [8, 11]) to y = 11. 12 m × 12 m, 0.1 m cells.
sim::World lCorridor() {
  const int n = 120;
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(n * n), 1);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const double x = 0.1 * (c + 0.5);
      const double y = 0.1 * (r + 0.5);
      const bool leg1 = x > 1.0 && x < 11.0 && y > 1.0 && y < 4.0;
      const bool leg2 = x > 8.0 && x < 11.0 && y > 1.0 && y < 11.0;
      if (leg1 || leg2) occ[static_cast<std::size_t>(r * n + c)] = 0;
    }
  }
  return sim::World::fromOccupancy(n, n, 0.1, Eigen::Vector2d::Zero(), std::move(occ), 3.0, {}, "L");
}

SliceGeometry geometryOf(const sim::World& w) { return {w.width(), w.height(), w.origin()}; }

/// The observed map after one LIDAR scan at the corridor's start.
OccupancyGrid2D observedAtStart(const sim::World& world) {
  sim::LidarOptions lo;
  lo.range_m = 4.0;  // short range: the corner is not seen yet
  sim::LidarModel lidar(world, lo, 1);
  OctomapMapper mapper;
  (void)mapper.insertLidarScan(lidar.scan(0, V3(2.0, 2.5, 1.5), 0.0), V3(2.0, 2.5, 1.5), 0.0);
  return mapper.slice(geometryOf(world));
}

TEST(MapPredictor, LidarCellsSeenFromFuturePosesBecomeKnownAndTheCurrentMapIsUnchanged) {
  const sim::World world = lCorridor();
  const OccupancyGrid2D current = observedAtStart(world);
  const OccupancyGrid2D before = current;
  sim::LidarOptions lidar;
  lidar.range_m = 4.0;
  apps::SimTrueWorld view(world, lidar);
  MapPredictor predictor(view, MapPredictorOptions{});
  // Flying on along the corridor, 5 m/s, LIDAR at 100 Hz over 0.2 s.
  const auto poses = MapPredictor::samplePoses(
      [](double t) { return SensorPose{V3(2.0 + 5.0 * t, 2.5, 1.5), 0.0}; }, 0.2, predictor.sensorRateHz());
  ASSERT_EQ(poses.size(), 20U);
  OccupancyGrid2D predicted;
  const PredictionStats st = predictor.predict(current, poses, predicted);
  EXPECT_EQ(st.poses, 20);
  EXPECT_EQ(st.rays, 20 * 100);
  EXPECT_GT(st.cells_revealed, 100);

  // The current map is untouched.
  ASSERT_EQ(current.cells().size(), before.cells().size());
  EXPECT_TRUE(std::equal(current.cells().begin(), current.cells().end(), before.cells().begin()));
  // A cell 5 m ahead was unknown (range 4 m from x = 2) and is free in the prediction (seen from x = 3).
  const CellIndex ahead = current.worldToCell({6.55, 2.55});
  EXPECT_EQ(current.at(ahead), CellState::kUnknown);
  EXPECT_EQ(predicted.at(ahead), CellState::kFree);
  // The corridor's end wall (x = 11) is within 4 m of the last pose (x = 3): not yet.
  EXPECT_EQ(predicted.at(predicted.worldToCell({11.05, 2.55})), CellState::kUnknown);
  // Known cells keep their state; every newly known cell agrees with the truth.
  int revealed = 0;
  for (int r = 0; r < current.height(); ++r) {
    for (int c = 0; c < current.width(); ++c) {
      const CellState was = current.at(c, r);
      const CellState now = predicted.at(c, r);
      if (was != CellState::kUnknown) {
        EXPECT_EQ(now, was);
      }
      if (was == CellState::kUnknown && now != CellState::kUnknown) {
        ++revealed;
        EXPECT_EQ(now == CellState::kOccupied, world.cellOccupied(c, r)) << c << "," << r;
      }
    }
  }
  EXPECT_EQ(revealed, st.cells_revealed);
}

TEST(MapPredictor, StereoRaysRevealTheCameraFieldOfViewAtTheSliceHeight) {
  const sim::World world = lCorridor();
  const OccupancyGrid2D current(world.width(), world.height(), 0.1, world.origin());  // nothing seen yet
  MapPredictorOptions o;
  o.sensor = PredictionSensor::kStereo;
  o.stereo_max_depth_m = 5.0;
  o.stereo_rays = 64;
  o.sensor_rate_hz = 30.0;
  apps::SimTrueWorld view(world, sim::LidarOptions{});
  MapPredictor predictor(view, o);
  // Looking up the second leg from the corner.
  const std::vector<SensorPose> poses = {{V3(9.5, 2.5, 1.5), std::numbers::pi / 2.0}};
  const OccupancyGrid2D predicted = predictor.predict(current, poses);
  const auto count = [&](double x0, double x1, double y0, double y1, CellState s) {
    int n = 0;
    for (double y = y0 + 0.05; y < y1; y += 0.1) {
      for (double x = x0 + 0.05; x < x1; x += 0.1) n += predicted.at(predicted.worldToCell({x, y})) == s ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(count(9.0, 10.0, 6.0, 6.1, CellState::kFree), 10);     // 3.5 m ahead: the whole row
  EXPECT_EQ(count(9.0, 10.0, 8.0, 9.0, CellState::kUnknown), 100); // beyond 5 m
  EXPECT_EQ(count(8.0, 11.0, 1.0, 2.4, CellState::kUnknown), 30 * 14);  // behind the camera
  // The side walls x in [7.9, 8) and [11, 11.1) are hit within the 86° field of view.
  EXPECT_GE(count(7.9, 8.0, 4.0, 6.0, CellState::kOccupied), 10);
  EXPECT_GE(count(11.0, 11.1, 4.0, 6.0, CellState::kOccupied), 10);
  for (int r = 0; r < predicted.height(); ++r) {
    for (int c = 0; c < predicted.width(); ++c) {
      const CellState s = predicted.at(c, r);
      if (s != CellState::kUnknown) {
        EXPECT_EQ(s == CellState::kOccupied, world.cellOccupied(c, r)) << c << "," << r;
      }
    }
  }
}

TEST(MapPredictor, NoPosesGiveACopy) {
  const sim::World world = lCorridor();
  const OccupancyGrid2D current = observedAtStart(world);
  apps::SimTrueWorld view(world, sim::LidarOptions{});
  MapPredictor predictor(view, MapPredictorOptions{});
  OccupancyGrid2D predicted;
  const PredictionStats st = predictor.predict(current, {}, predicted);
  EXPECT_EQ(st.cells_revealed, 0);
  EXPECT_TRUE(std::equal(current.cells().begin(), current.cells().end(), predicted.cells().begin()));
  EXPECT_TRUE(MapPredictor::samplePoses([](double) { return SensorPose{}; }, 0.0, 100.0).empty());
  // 0.05 s at 30 Hz: one frame (t = 1/30 s).
  EXPECT_EQ(MapPredictor::samplePoses([](double) { return SensorPose{}; }, 0.05, 30.0).size(), 1U);
}

/// A world of one round room: every ray meets a wall `radius_m` from the origin.
class RoundRoom final : public TrueWorldView {
 public:
  explicit RoundRoom(double radius_m) : radius_m_(radius_m) {}
  void lidarScan(const Eigen::Vector3d& /*p_SinW*/, double /*yaw*/, core::LidarScan& out) override {
    out.angle_min = -0.5;
    out.angle_increment = 0.5;
    out.range_max = 10.0;
    out.beam_count = 3;
    for (int k = 0; k < 3; ++k) out.ranges[static_cast<std::size_t>(k)] = static_cast<float>(radius_m_);
  }
  [[nodiscard]] TrueRayHit raycast2D(const Eigen::Vector2d& /*origin_W*/, const Eigen::Vector2d& /*dir_W*/,
                                     double max_range_m) const override {
    return radius_m_ <= max_range_m ? TrueRayHit{true, radius_m_} : TrueRayHit{false, max_range_m};
  }

 private:
  double radius_m_;
};

TEST(MapPredictor, ReadsTheTrueWorldOnlyThroughItsView) {
  const OccupancyGrid2D current(100, 100, 0.1, Eigen::Vector2d::Zero());  // 10 m x 10 m, unknown
  RoundRoom room(2.0);
  MapPredictorOptions o;  // LIDAR
  MapPredictor lidar(room, o);
  const std::vector<SensorPose> pose = {{V3(5.05, 5.05, 1.5), 0.0}};
  const OccupancyGrid2D by_lidar = lidar.predict(current, pose);
  // The centre beam: free up to the wall 2 m ahead, the wall cell occupied, nothing beyond.
  EXPECT_EQ(by_lidar.at(by_lidar.worldToCell({6.55, 5.05})), CellState::kFree);
  EXPECT_EQ(by_lidar.at(by_lidar.worldToCell({7.05, 5.05})), CellState::kOccupied);
  EXPECT_EQ(by_lidar.at(by_lidar.worldToCell({7.55, 5.05})), CellState::kUnknown);
  EXPECT_EQ(by_lidar.at(by_lidar.worldToCell({3.05, 5.05})), CellState::kUnknown);  // behind: no beam

  o.sensor = PredictionSensor::kStereo;
  o.stereo_max_depth_m = 1.0;  // the wall is out of depth: free space only
  MapPredictor stereo(room, o);
  const OccupancyGrid2D by_stereo = stereo.predict(current, pose);
  EXPECT_EQ(by_stereo.at(by_stereo.worldToCell({5.85, 5.05})), CellState::kFree);
  EXPECT_EQ(by_stereo.at(by_stereo.worldToCell({7.05, 5.05})), CellState::kUnknown);
}

}  // namespace
}  // namespace aerobat::mapping
