#include "aerobat/estimation/stereo_front_end.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "aerobat/estimation/stereo_camera_model.hpp"
#include "aerobat/model/camera_rig.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"
#include "flight_fixture.hpp"

namespace aerobat::estimation {
namespace {

/// Bilinear sample of a truth image at a sub-pixel position (pixel centres at integers).
double sample(const sim::ImageF32& img, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double a = x - x0, b = y - y0;
  auto at = [&](int r, int c) {
    return static_cast<double>(img.at(std::clamp(r, 0, img.height - 1), std::clamp(c, 0, img.width - 1)));
  };
  return (1 - a) * (1 - b) * at(y0, x0) + a * (1 - b) * at(y0, x0 + 1) + (1 - a) * b * at(y0 + 1, x0) +
         a * b * at(y0 + 1, x0 + 1);
}

/// Is the surface around (x, y) one plane? Disparity is affine in the pixel coordinates on a
/// plane, so its second differences vanish away from depth edges.
bool onOnePlane(const sim::ImageF32& disparity, double x, double y) {
  const int c = static_cast<int>(std::lround(x)), r = static_cast<int>(std::lround(y));
  auto d = [&](int dr, int dc) {
    return disparity.at(std::clamp(r + dr, 0, disparity.height - 1), std::clamp(c + dc, 0, disparity.width - 1));
  };
  const float centre = 2.0F * d(0, 0);
  for (const auto& [dr, dc] : {std::pair{0, 3}, std::pair{3, 0}, std::pair{3, 3}, std::pair{3, -3}}) {
    if (std::fabs(d(dr, dc) + d(-dr, -dc) - centre) > 0.05F) return false;
  }
  return true;
}

/// The straight part of the hallway flight (6 m/s, 30 Hz), rendered, through the front end.
class FrontEndOnHallway : public ::testing::Test {
 protected:
  struct Frame {
    FeatureFrame features;
    sim::StereoTruth truth;
    CameraPoseW camera;  ///< true left camera
    FrontEndStats stats;
  };

  static void SetUpTestSuite() {
    const sim::World world = sim::World::loadFile(testing::sourcePath("config/worlds/hallway.yaml"));
    sim::StereoCamera camera(world, sim::CameraOptions{}, 1);
    const testing::KinematicFlight flight(testing::hallwayCornerProfile());
    StereoFrontEnd front_end(FrontEndOptions{});
    frames_ = new std::vector<Frame>();
    for (int k = 0; k < kFrames; ++k) {
      const double t = k / 30.0;
      const testing::FlightSample s = flight.at(t);
      Frame f;
      const auto stereo = camera.render(core::secondsToNs(t), s.p_W, s.yaw, &f.truth);
      front_end.process(*stereo, f.features);
      f.stats = front_end.lastStats();
      const model::CameraPose left = model::StereoRig::leftPose(s.p_W, s.yaw);  // where it rendered
      f.camera.R_CtoW = left.R_CtoW;
      f.camera.p_CinW = left.p_CinW;
      frames_->push_back(std::move(f));
    }
  }
  static void TearDownTestSuite() {
    delete frames_;
    frames_ = nullptr;
  }

  static constexpr int kFrames = 75;  // 2.5 s, 15 m at 6 m/s
  static std::vector<Frame>* frames_;
};
std::vector<FrontEndOnHallway::Frame>* FrontEndOnHallway::frames_ = nullptr;

TEST_F(FrontEndOnHallway, KeepsAFullSpreadOfFeatures) {
  const FrontEndOptions o;
  for (const Frame& f : *frames_) {
    EXPECT_GE(static_cast<int>(f.features.features.size()), o.max_features * 8 / 10);
    EXPECT_LE(static_cast<int>(f.features.features.size()), o.max_features + o.grid_rows * o.grid_cols);
  }
  // Spread: features in most grid cells of a mid-sequence frame.
  std::set<int> cells;
  for (const StereoFeature& s : (*frames_)[40].features.features) {
    cells.insert(static_cast<int>(s.uv_left.y() / 60.0) * 5 + static_cast<int>(s.uv_left.x() / 64.0));
  }
  EXPECT_GE(cells.size(), 16U);
}

TEST_F(FrontEndOnHallway, IdsAndTrackLengthsAreConsistent) {
  // Ids are unique within a frame; a track's length grows by one per frame while tracked.
  std::map<std::int64_t, int> last_length;
  for (const Frame& f : *frames_) {
    std::set<std::int64_t> ids;
    std::map<std::int64_t, int> now;
    for (const StereoFeature& s : f.features.features) {
      EXPECT_TRUE(ids.insert(s.id).second);
      const auto it = last_length.find(s.id);
      EXPECT_EQ(s.track_length, it == last_length.end() ? 1 : it->second + 1);
      now[s.id] = s.track_length;
    }
    last_length = now;
  }
}

TEST_F(FrontEndOnHallway, TracksSurviveWhileTheirPointStaysInView) {
  // In forward flight down a corridor most corners near the image border leave the view within
  // a few frames, so raw track lengths say little. Compare each new feature's track with the
  // number of frames its true scene point stays inside the image (truth depth + true poses).
  const StereoCameraModel model((*frames_)[0].features.intrinsics);
  const StereoIntrinsics& k = model.intrinsics();
  std::map<std::int64_t, int> reached;  // longest track length per id
  for (const Frame& f : *frames_) {
    for (const StereoFeature& s : f.features.features) reached[s.id] = std::max(reached[s.id], s.track_length);
  }
  const double margin = FrontEndOptions{}.border_px + 1.0;
  int could_10 = 0, did_10 = 0;
  for (std::size_t i = 0; i + 10 < frames_->size(); ++i) {
    const Frame& f = (*frames_)[i];
    for (const StereoFeature& s : f.features.features) {
      if (s.track_length != 1 || !onOnePlane(f.truth.disparity, s.uv_left.x(), s.uv_left.y())) continue;
      const double z = sample(f.truth.depth, s.uv_left.x(), s.uv_left.y());
      const Eigen::Vector3d p = f.camera.R_CtoW * Eigen::Vector3d((s.uv_left.x() - k.cx) / k.fx * z,
                                                                  (s.uv_left.y() - k.cy) / k.fy * z, z) +
                                f.camera.p_CinW;
      int visible = 1;
      for (std::size_t j = i + 1; j < i + 10; ++j) {
        Eigen::Vector4d uv;
        const bool in = model.project((*frames_)[j].camera, p, uv) && uv[0] > margin && uv[2] > margin &&
                        uv[0] < 319 - margin && uv[1] > margin && uv[1] < 239 - margin;
        if (!in) break;
        ++visible;
      }
      if (visible < 10) continue;  // leaves the view: a short track is expected
      ++could_10;
      if (reached[s.id] >= 10) ++did_10;
    }
  }
  std::cout << "of " << could_10 << " new features whose point stays in view for 10 frames (1/3 s), "
            << 100.0 * did_10 / could_10 << " % were tracked for all 10\n";
  EXPECT_GT(could_10, 100);
  EXPECT_GT(did_10, could_10 * 6 / 10);
}

TEST_F(FrontEndOnHallway, StereoMatchesAgreeWithTheRenderedDisparity) {
  int within_1px = 0, total = 0;
  double abs_sum = 0.0;
  for (const Frame& f : *frames_) {
    for (const StereoFeature& s : f.features.features) {
      const double d = s.uv_left.x() - s.uv_right.x();
      const double truth = sample(f.truth.disparity, s.uv_left.x(), s.uv_left.y());
      const double e = std::fabs(d - truth);
      ++total;
      if (e < 1.0) ++within_1px;
      abs_sum += std::min(e, 5.0);
      EXPECT_LT(std::fabs(s.uv_left.y() - s.uv_right.y()), FrontEndOptions{}.stereo_max_dv_px + 1e-9);
    }
  }
  std::cout << "stereo: " << 100.0 * within_1px / total << " % of " << total
            << " matches within 1 px of the true disparity, mean |error| " << abs_sum / total << " px\n";
  EXPECT_GT(within_1px, total * 95 / 100);
  EXPECT_LT(abs_sum / total, 0.3);
}

TEST_F(FrontEndOnHallway, TracksFollowTheTrueScenePoints) {
  // Back-project each new feature with the true depth (away from depth edges), then compare its
  // tracked position 10 frames later with the true projection of that point.
  const StereoCameraModel model((*frames_)[0].features.intrinsics);
  const StereoIntrinsics& k = model.intrinsics();
  std::map<std::int64_t, Eigen::Vector3d> points;
  int checked = 0, within_1px = 0;
  std::vector<double> errors;
  for (const Frame& f : *frames_) {
    for (const StereoFeature& s : f.features.features) {
      if (s.track_length == 1) {
        if (!onOnePlane(f.truth.disparity, s.uv_left.x(), s.uv_left.y())) continue;
        const double z = sample(f.truth.depth, s.uv_left.x(), s.uv_left.y());
        const Eigen::Vector3d p_C((s.uv_left.x() - k.cx) / k.fx * z, (s.uv_left.y() - k.cy) / k.fy * z, z);
        points[s.id] = f.camera.R_CtoW * p_C + f.camera.p_CinW;
      } else if (s.track_length == 11 && points.count(s.id) != 0) {
        Eigen::Vector4d uv;
        if (!model.project(f.camera, points[s.id], uv)) continue;
        ++checked;
        errors.push_back((uv.head<2>() - s.uv_left).norm());
        if (errors.back() < 1.0) ++within_1px;
      }
    }
  }
  std::sort(errors.begin(), errors.end());
  std::cout << "temporal: " << 100.0 * within_1px / checked << " % of " << checked
            << " tracks within 1 px of the true point after 10 frames, median " << errors[errors.size() / 2]
            << " px, 90 % " << errors[errors.size() * 9 / 10] << " px\n";
  // Translation-only KLT drifts while the near walls loom by ~10 % per frame (a random walk per
  // frame). A regression guard on the figures measured when it was written (docs/benchmarks.md,
  // timing in the test harness: stereo front end).
  EXPECT_GT(checked, 150);
  EXPECT_LT(errors[errors.size() / 2], 1.0);
  EXPECT_GT(within_1px, checked / 2);
}

TEST_F(FrontEndOnHallway, CountersAddUp) {
  for (std::size_t k = 1; k < frames_->size(); ++k) {
    const FrontEndStats& s = (*frames_)[k].stats;
    const int before = static_cast<int>((*frames_)[k - 1].features.features.size());
    EXPECT_EQ(before, s.tracked + s.lost_klt + s.lost_backward + s.lost_ransac);
    EXPECT_EQ(s.features, s.tracked - s.lost_stereo + s.detected);
  }
}

TEST(StereoFrontEnd, IsDeterministic) {
  // Lockstep runs must be bit-identical for a seed: same frames, same features.
  const sim::World world = sim::World::loadFile(testing::sourcePath("config/worlds/hallway.yaml"));
  const testing::KinematicFlight flight(testing::hallwayCornerProfile());
  std::vector<FeatureFrame> runs[2];
  for (auto& run : runs) {
    sim::StereoCamera camera(world, sim::CameraOptions{}, 4);
    StereoFrontEnd fe(FrontEndOptions{});
    for (int k = 0; k < 15; ++k) {
      const testing::FlightSample s = flight.at(k / 30.0);
      run.push_back(fe.process(*camera.render(0, s.p_W, s.yaw)));
    }
  }
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    ASSERT_EQ(runs[0][k].features.size(), runs[1][k].features.size());
    for (std::size_t i = 0; i < runs[0][k].features.size(); ++i) {
      EXPECT_EQ(runs[0][k].features[i].id, runs[1][k].features[i].id);
      EXPECT_EQ(runs[0][k].features[i].uv_left, runs[1][k].features[i].uv_left);
      EXPECT_EQ(runs[0][k].features[i].uv_right, runs[1][k].features[i].uv_right);
    }
  }
}

TEST(StereoFrontEnd, EmptyFrameGivesNoFeaturesAndResetRestartsTracks) {
  StereoFrontEnd fe(FrontEndOptions{});
  core::StereoFrame empty;
  empty.fx = empty.fy = 171.7;
  EXPECT_TRUE(fe.process(empty).features.empty());
  const sim::World world = sim::World::loadFile(testing::sourcePath("config/worlds/hallway.yaml"));
  const sim::StereoRender r = sim::renderStereoPair(world, sim::CameraOptions{}, Eigen::Vector3d(8, 9.6, 1.5), 0.0);
  const FeatureFrame a = fe.process(r.frame);
  ASSERT_FALSE(a.features.empty());
  EXPECT_DOUBLE_EQ(a.intrinsics.baseline_m, r.frame.baseline_m);
  const FeatureFrame b = fe.process(r.frame);  // same image: everything tracked
  EXPECT_GE(b.features.size(), a.features.size());
  EXPECT_EQ(b.features.front().track_length, 2);
  fe.reset();
  const FeatureFrame c = fe.process(r.frame);
  EXPECT_EQ(c.features.front().track_length, 1);
  EXPECT_GT(c.features.front().id, b.features.back().id);  // ids never repeat
}

}  // namespace
}  // namespace aerobat::estimation
