#include "aerobat/estimation/s_ukf_lg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "flight_runner.hpp"

namespace aerobat::estimation {
namespace {

using testing::Camera;
using testing::RunOptions;
using testing::RunResult;

const sim::World& hallway() {
  static const sim::World w = sim::World::loadFile(testing::sourcePath("config/worlds/hallway.yaml"));
  return w;
}

TEST(SUkfLg, ConsistentOnTheHallwayCornerWithLandmarks) {
  // Monte Carlo over seeds (IMU noise and bias signs, pixel noise, initial error drawn from the
  // initial covariance): the average NEES of each 3-dof block should be close to 3.
  const int runs = 25;
  double att = 0.0, vel = 0.0, pos = 0.0, final_err = 0.0, dr_final = 0.0;
  double worst_att = 0.0, worst_pos = 0.0;
  std::uint64_t used = 0, gated = 0;
  std::vector<double> att_t, pos_t;
  int n = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    RunOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    const RunResult r = testing::runFlight(hallway(), o);
    ASSERT_EQ(r.status.health, EstimatorHealth::kOk) << "seed " << seed;
    att_t.resize(r.samples.size(), 0.0);
    pos_t.resize(r.samples.size(), 0.0);
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      const testing::RunSample& s = r.samples[i];
      att_t[i] += s.neesAtt() / runs;
      pos_t[i] += s.neesPos() / runs;
      if (s.t < 1.0) continue;
      att += s.neesAtt();
      vel += s.neesVel();
      pos += s.neesPos();
      ++n;
    }
    final_err += r.last().pos_err.norm() / runs;
    dr_final += r.last().dr_pos_err / runs;
    used += r.stats.features_used;
    gated += r.stats.features_gated;
  }
  att /= n;
  vel /= n;
  pos /= n;
  for (std::size_t i = 2; i < att_t.size(); ++i) {
    worst_att = std::max(worst_att, att_t[i]);
    worst_pos = std::max(worst_pos, pos_t[i]);
  }
  std::cout << runs << " runs, 9 s hallway corner, landmark camera: average NEES attitude " << att
            << ", velocity " << vel << ", position " << pos << " (worst 0.5 s sample: attitude " << worst_att
            << ", position " << worst_pos << "); final position error " << final_err
            << " m (dead reckoning " << dr_final << " m); " << 100.0 * gated / (used + gated)
            << " % of features gated\n";
  EXPECT_GT(att, 1.5);
  EXPECT_LT(att, 6.0);
  EXPECT_GT(pos, 1.5);
  EXPECT_LT(pos, 6.0);
  EXPECT_GT(vel, 1.5);
  EXPECT_LT(vel, 6.0);
  EXPECT_LT(worst_att, 8.0);
  EXPECT_LT(worst_pos, 8.0);
  EXPECT_LT(final_err, 0.6);
  EXPECT_GT(dr_final, 5.0 * final_err);
  EXPECT_LT(gated, (used + gated) / 5);
}

TEST(SUkfLg, ThesisSimplifiedTestCaseStraightHallwayLandmarkGroup) {
  // Thesis §5.4: straight hallway, one group of 12 landmarks on the left wall, camera at 100 Hz,
  // 6 m/s from x = 4 to the goal at x = 36 (~5.3 s). The thesis reports a mean final position
  // error of 0.25 m over ten runs (without the visibility cost).
  const sim::World world = sim::World::loadFile(testing::sourcePath("config/worlds/straight_features.yaml"));
  const int runs = 10;
  double final_err = 0.0, dr_final = 0.0, final_sigma = 0.0, err_in_view = 0.0;
  for (int seed = 1; seed <= runs; ++seed) {
    RunOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.profile = testing::FlightProfile{};
    o.profile.p0_W = Eigen::Vector3d(4.0, 2.6, 1.5);
    o.profile.duration = 5.3;
    o.camera_rate_hz = 100.0;
    o.sample_period_s = 0.1;
    o.perturb_initial_state = false;  // the thesis starts from the known state
    const RunResult r = testing::runFlight(world, o);
    ASSERT_EQ(r.status.health, EstimatorHealth::kOk);
    EXPECT_GT(r.stats.features_used, 50U);
    err_in_view += r.samples[15].pos_err.norm() / runs;  // t = 1.5 s, the group still in view
    final_err += r.last().pos_err.norm() / runs;
    dr_final += r.last().dr_pos_err / runs;
    final_sigma += std::sqrt(r.last().P.block<3, 3>(6, 6).trace()) / runs;
  }
  std::cout << "thesis §5.4 case, " << runs << " runs: mean position error " << err_in_view
            << " m at 1.5 s (landmarks in view), " << final_err << " m at the goal (filter sigma " << final_sigma
            << " m; thesis 0.25 m), dead reckoning " << dr_final << " m\n";
  // The group is in view for ~1.6 s, mostly 6-10 m away (2-3 px disparity); the remaining 3.7 s
  // are IMU-only. With the thesis' per-sample noise (1 m/s^2, 0.1 rad/s at 100 Hz) that alone
  // spreads the position by ~0.4 m (accelerometer) plus ~0.5 m (tilt random walk through
  // gravity) even from a perfectly known state, so the thesis' 0.25 m is not reachable with
  // these figures; we check that the filter is accurate while it sees the group, beats dead
  // reckoning at the goal and stays consistent (error within its own sigma).
  EXPECT_LT(err_in_view, 0.15);
  EXPECT_LT(final_err, 0.75 * dr_final);
  EXPECT_LT(final_err, 1.5 * final_sigma);
}

/// A short landmark flight driven by hand, for the interface tests.
class SUkfLgDriven : public ::testing::Test {
 protected:
  SUkfLgDriven() : flight_(testing::hallwayCornerProfile()), imu_(sim::ImuOptions{}, 3), camera_(hallway(), {}, 3) {}

  void start(SUkfLg& f) { f.reset(testing::truthNav(flight_.at(0.0), 0)); }
  core::ImuSample imuAt(core::TimeNs t) {
    const testing::FlightSample s = flight_.at(core::nsToSeconds(t));
    return imu_.measure(t, s.specific_force_B, s.omega_B);
  }
  FeatureFrame landmarksAt(core::TimeNs t) {
    const testing::FlightSample s = flight_.at(core::nsToSeconds(t));
    sim::LandmarkFrame lf;
    camera_.observe(t, s.p_W, s.yaw, lf);
    return toFeatureFrame(lf);
  }
  /// Fly from t_from (exclusive) to t_to at 100 Hz with frames every 3rd sample.
  void fly(SUkfLg& f, core::TimeNs t_from, core::TimeNs t_to) {
    for (core::TimeNs t = t_from + kDt; t <= t_to; t += kDt) {
      f.addImu(imuAt(t));
      if ((t / kDt) % 3 == 0) f.addLandmarks(landmarksAt(t));
    }
  }
  static constexpr core::TimeNs kDt = 10 * core::kNsPerMs;
  testing::KinematicFlight flight_;
  sim::ImuModel imu_;
  sim::LandmarkCamera camera_;
};

TEST_F(SUkfLgDriven, StateAtPropagatesFromTheLastUpdateWithTheBufferedImu) {
  SUkfLg f;
  start(f);
  fly(f, 0, core::secondsToNs(2.0));
  const NavState now = f.current();
  EXPECT_EQ(now.t_ns, core::secondsToNs(2.0));
  // The filter sits at the last frame (or lags the IMU by at most max_frame_delay_s).
  const core::TimeNs t_filter = f.filterState().imu.t_ns;
  EXPECT_LT(t_filter, now.t_ns);
  EXPECT_GE(t_filter, now.t_ns - core::secondsToNs(f.options().max_frame_delay_s));
  const NavState same = f.stateAt(now.t_ns);
  EXPECT_TRUE(same.p_W.isApprox(now.p_W));
  // In between: close to the truth at that time; the output covariance grows with time.
  const core::TimeNs t_mid = (t_filter + now.t_ns) / 2;
  const NavState mid = f.stateAt(t_mid);
  EXPECT_EQ(mid.t_ns, t_mid);
  EXPECT_LT((mid.p_W - flight_.at(core::nsToSeconds(t_mid)).p_W).norm(), 0.3);
  EXPECT_LE(mid.cov_diag[6], now.cov_diag[6]);
  // Beyond the last sample: held IMU measurement, 50 ms ahead, about 0.3 m further along.
  const NavState ahead = f.stateAt(now.t_ns + 5 * kDt);
  EXPECT_NEAR((ahead.p_W - now.p_W).norm(), 0.05 * now.v_W.norm(), 0.02);
  // Before the filter time: the filter's own state.
  EXPECT_EQ(f.stateAt(0).t_ns, f.filterState().imu.t_ns);
}

TEST_F(SUkfLgDriven, AFrameAheadOfTheImuWaitsAndALateOneIsDropped) {
  EstimatorOptions o;
  o.max_frame_delay_s = 0.0;
  SUkfLg f(o);
  start(f);
  fly(f, 0, core::secondsToNs(0.5));
  const std::uint64_t processed = f.stats().frames_processed;
  const core::TimeNs t1 = core::secondsToNs(0.5) + kDt;
  f.addLandmarks(landmarksAt(t1));  // the IMU has not reached t1 yet
  EXPECT_EQ(f.stats().frames_processed, processed);
  f.addImu(imuAt(t1));
  EXPECT_EQ(f.stats().frames_processed, processed + 1);
  EXPECT_EQ(f.filterState().clones.back().t_ns, t1);
  f.addLandmarks(landmarksAt(t1 - 3 * kDt));  // older than the filter: dropped
  EXPECT_EQ(f.stats().frames_late, 1U);
  EXPECT_EQ(f.stats().frames_processed, processed + 1);
  // Two frames ahead of the IMU, the second older than the first: out of order, dropped.
  f.addLandmarks(landmarksAt(t1 + 2 * kDt));
  f.addLandmarks(landmarksAt(t1 + kDt / 2));
  EXPECT_EQ(f.stats().frames_late, 2U);
  f.addImu(imuAt(t1 + kDt));
  f.addImu(imuAt(t1 + 2 * kDt));
  EXPECT_EQ(f.stats().frames_processed, processed + 2);
  FeatureFrame no_intrinsics = landmarksAt(t1 + 3 * kDt);
  no_intrinsics.intrinsics.fx = 0.0;
  f.addImu(imuAt(t1 + 3 * kDt));
  f.addLandmarks(no_intrinsics);
  EXPECT_EQ(f.stats().frames_invalid, 1U);
  // While the IMU is silent, at most kMaxPendingFrames frames wait; older ones are dropped.
  for (std::size_t i = 1; i <= SUkfLg::kMaxPendingFrames + 3; ++i) {
    f.addLandmarks(landmarksAt(t1 + static_cast<core::TimeNs>(3 + i) * kDt));
  }
  EXPECT_EQ(f.stats().frames_late, 2U + 3U);
}

TEST_F(SUkfLgDriven, KeepsTheSlidingWindowAtItsSize) {
  EstimatorOptions o;
  o.window = 5;
  SUkfLg f(o);
  start(f);
  fly(f, 0, core::secondsToNs(1.5));
  EXPECT_EQ(static_cast<int>(f.filterState().clones.size()), 5);
  EXPECT_EQ(f.filterState().dim(), 15 + 6 * 5);
  EXPECT_GT(f.stats().updates, 10U);
  for (std::size_t i = 1; i < f.filterState().clones.size(); ++i) {
    EXPECT_GT(f.filterState().clones[i].t_ns, f.filterState().clones[i - 1].t_ns);
  }
}

TEST_F(SUkfLgDriven, FrameStrideClonesEveryKthFrameAndKeepsTracking) {
  // Frames every 30 ms; with frame_stride 3 the clones are 90 ms apart, so the same window of 5
  // spans three times as much flight, and the filter still updates and follows the truth.
  EstimatorOptions o;
  o.window = 5;
  o.frame_stride = 3;
  SUkfLg f(o);
  start(f);
  fly(f, 0, core::secondsToNs(1.5));
  const SUkfLgStats& s = f.stats();
  EXPECT_EQ(s.frames, s.frames_processed + s.frames_skipped);
  EXPECT_EQ(s.frames_processed, (s.frames + 2) / 3);  // the 1st, 4th, 7th, ... frame
  const auto& clones = f.filterState().clones;
  ASSERT_EQ(static_cast<int>(clones.size()), 5);
  for (std::size_t i = 1; i < clones.size(); ++i) {
    EXPECT_EQ(clones[i].t_ns - clones[i - 1].t_ns, 9 * kDt);
  }
  EXPECT_GT(s.updates, 5U);
  EXPECT_GT(s.features_used, 20U);
  const NavState now = f.current();
  EXPECT_LT((now.p_W - flight_.at(core::nsToSeconds(now.t_ns)).p_W).norm(), 0.3);
  // A stride of 1 clones every frame (the default).
  SUkfLg every(EstimatorOptions{});
  start(every);
  fly(every, 0, core::secondsToNs(1.5));
  EXPECT_EQ(every.stats().frames_processed, every.stats().frames);
  EXPECT_EQ(every.stats().frames_skipped, 0U);
}

TEST_F(SUkfLgDriven, NanImuSampleIsDetectedAndResetRecovers) {
  SUkfLg f;
  EXPECT_EQ(f.status().health, EstimatorHealth::kUninitialised);
  f.addImu(imuAt(kDt));  // ignored before reset
  EXPECT_EQ(f.stats().imu_samples, 0U);
  start(f);
  fly(f, 0, core::secondsToNs(1.0));
  ASSERT_EQ(f.status().health, EstimatorHealth::kOk);
  const NavState good = f.current();

  core::ImuSample bad = imuAt(core::secondsToNs(1.0) + kDt);
  bad.accel_B.x() = std::numeric_limits<double>::quiet_NaN();
  f.addImu(bad);
  EXPECT_EQ(f.status().health, EstimatorHealth::kDiverged);
  EXPECT_EQ(f.status().reason, DivergenceReason::kNonFiniteState);
  EXPECT_EQ(f.status().t_diverged_ns, bad.header.t_sample_ns);
  EXPECT_EQ(f.status().divergences, 1U);
  // The last healthy estimate stays available and finite; inputs are ignored.
  EXPECT_TRUE(f.current().p_W.allFinite());
  EXPECT_TRUE(f.current().p_W.isApprox(good.p_W));
  const std::uint64_t samples = f.stats().imu_samples;
  fly(f, core::secondsToNs(1.0) + kDt, core::secondsToNs(1.2));
  EXPECT_EQ(f.stats().imu_samples, samples);
  EXPECT_TRUE(f.stateAt(core::secondsToNs(1.2)).p_W.isApprox(good.p_W));

  // Reset from the truth (what the estimation task does with the sim's state) and carry on.
  const core::TimeNs t_reset = core::secondsToNs(1.2);
  f.reset(testing::truthNav(flight_.at(1.2), t_reset));
  EXPECT_EQ(f.status().health, EstimatorHealth::kOk);
  EXPECT_EQ(f.status().divergences, 1U);
  fly(f, t_reset, core::secondsToNs(2.5));
  EXPECT_EQ(f.status().health, EstimatorHealth::kOk);
  EXPECT_LT((f.current().p_W - flight_.at(2.5).p_W).norm(), 0.3);
  EXPECT_GT(f.stats().updates, 5U);
}

TEST_F(SUkfLgDriven, ExplodingPositionCovarianceIsDetected) {
  EstimatorOptions o;
  o.divergence_position_sigma_m = 0.5;
  SUkfLg f(o);
  start(f);
  core::TimeNs t = 0;
  while (f.status().health == EstimatorHealth::kOk && t < core::secondsToNs(20.0)) {
    t += kDt;
    f.addImu(imuAt(t));  // IMU only: the position sigma grows without bound
  }
  EXPECT_EQ(f.status().health, EstimatorHealth::kDiverged);
  EXPECT_EQ(f.status().reason, DivergenceReason::kCovarianceExploded);
  EXPECT_LT(t, core::secondsToNs(20.0));
  EXPECT_STREQ(reasonName(f.status().reason), "position covariance exploded");
  EXPECT_STREQ(healthName(f.status().health), "diverged");
}

TEST(Estimator, InterfaceDefaultsKeepTheBaselineWorking) {
  ImuDeadReckoning dr;
  Estimator& e = dr;
  e.reset(NavState{});
  core::StereoFrame frame;
  e.addFrame(frame);        // default: ignored
  e.addLandmarks({});       // default: ignored
  EXPECT_EQ(e.status().health, EstimatorHealth::kOk);
  EXPECT_EQ(e.stateAt(123).t_ns, e.current().t_ns);
}

}  // namespace
}  // namespace aerobat::estimation
