// PoseHistory (pose_history.hpp): on-time measurements are placed from the newest estimate as
// ever; a late one from the estimate read just before its sample time.
#include "aerobat/apps/pose_history.hpp"

#include <gtest/gtest.h>

namespace aerobat::apps {
namespace {

using core::kNsPerMs;

/// Level flight along x at `vx` m/s from x = `x0`, yawing at `yaw_rate` rad/s from yaw `yaw0`.
core::StateVector state(double x0, double vx, double yaw0, double yaw_rate) {
  core::StateVector x = core::StateVector::Zero();
  x[core::sx::kPos] = x0;
  x[core::sx::kEuler + 2] = yaw0;
  x[core::sx::kVel] = vx;
  x[core::sx::kOmega + 2] = yaw_rate;
  return x;
}

void expectPose(const core::PoseYaw& got, const core::PoseYaw& want) {
  EXPECT_NEAR((got.p_BinW - want.p_BinW).norm(), 0.0, 1e-12);
  EXPECT_NEAR(got.yaw, want.yaw, 1e-12);
}

TEST(PoseHistory, OnTimeMeasurementsAreExtrapolatedFromTheNewestEstimate) {
  PoseHistory h;
  EXPECT_TRUE(h.empty());
  const core::StateVector a = state(0.0, 6.0, 0.0, 0.0), b = state(0.3, 6.0, 0.1, 2.0);
  h.add(a, 0);
  // One estimate: everything from it.
  expectPose(h.poseAt(-30 * kNsPerMs), core::extrapolatePose(a, -0.03));
  h.add(b, 50 * kNsPerMs);
  // At or after the estimate before the newest: from the newest, forward or back.
  for (core::TimeNs t : {0 * kNsPerMs, 30 * kNsPerMs, 60 * kNsPerMs}) {
    expectPose(h.poseAt(t), core::extrapolatePose(b, core::nsToSeconds(t - 50 * kNsPerMs)));
  }
}

TEST(PoseHistory, ALateMeasurementIsPlacedFromTheEstimateJustBeforeIt) {
  PoseHistory h;
  for (int k = 0; k < 6; ++k) h.add(state(0.3 * k, 6.0, 0.1 * k, 2.0), k * 50 * kNsPerMs);
  // Sampled at 110 ms, read after the estimates of 200 and 250 ms: from the one of 100 ms.
  expectPose(h.poseAt(110 * kNsPerMs), core::extrapolatePose(state(0.3 * 2, 6.0, 0.2, 2.0), 0.01));
  // Exactly at an estimate's time: that estimate.
  expectPose(h.poseAt(150 * kNsPerMs), core::extrapolatePose(state(0.9, 6.0, 0.3, 2.0), 0.0));
  // Older than everything kept: from the oldest.
  expectPose(h.poseAt(-20 * kNsPerMs), core::extrapolatePose(state(0.0, 6.0, 0.0, 2.0), -0.02));
}

TEST(PoseHistory, KeepsTheNewestEstimatesAndIgnoresOnesNotNewer) {
  PoseHistory h;
  for (std::size_t k = 0; k < PoseHistory::kCapacity + 4; ++k) {
    h.add(state(static_cast<double>(k), 6.0, 0.0, 0.0), static_cast<core::TimeNs>(k) * 50 * kNsPerMs);
  }
  h.add(state(99.0, 6.0, 0.0, 0.0), 10 * kNsPerMs);  // not newer: ignored
  const core::TimeNs newest = static_cast<core::TimeNs>(PoseHistory::kCapacity + 3) * 50 * kNsPerMs;
  expectPose(h.poseAt(newest), core::extrapolatePose(state(static_cast<double>(PoseHistory::kCapacity + 3), 6.0, 0.0, 0.0), 0.0));
  // The oldest kept is number 4 (the first four were overwritten).
  expectPose(h.poseAt(0), core::extrapolatePose(state(4.0, 6.0, 0.0, 0.0), -0.2));
}

}  // namespace
}  // namespace aerobat::apps
