// ReleaseGrid: the overrun (skip) policy shared by both executors.
#include "aerobat/middleware/release_grid.hpp"

#include <gtest/gtest.h>

namespace aerobat::middleware {
namespace {

constexpr core::TimeNs kP = 20 * core::kNsPerMs;

TEST(ReleaseGrid, ReleasesLieOnAFixedGrid) {
  const ReleaseGrid g(kP);
  EXPECT_EQ(g.releaseNs(0), 0);
  EXPECT_EQ(g.releaseNs(7), 7 * kP);
  const ReleaseGrid shifted(kP, 5);
  EXPECT_EQ(shifted.releaseNs(2), 5 + 2 * kP);
}

TEST(ReleaseGrid, StepWithinPeriodGoesToNextRelease) {
  const ReleaseGrid g(kP);
  const NextRelease n = g.next(3, g.releaseNs(3) + kP / 2);
  EXPECT_EQ(n.index, 4);
  EXPECT_EQ(n.skipped, 0U);
}

TEST(ReleaseGrid, StepEndingExactlyOnTheNextReleaseSkipsNothing) {
  const ReleaseGrid g(kP);
  const NextRelease n = g.next(3, g.releaseNs(4));
  EXPECT_EQ(n.index, 4);
  EXPECT_EQ(n.skipped, 0U);
}

TEST(ReleaseGrid, LongStepSkipsTheReleasesItRanOver) {
  const ReleaseGrid g(kP);
  // 2.5 periods: releases 4 and 5 are skipped, 6 is next.
  NextRelease n = g.next(3, g.releaseNs(3) + 5 * kP / 2);
  EXPECT_EQ(n.index, 6);
  EXPECT_EQ(n.skipped, 2U);
  // Just past the next release: one skipped.
  n = g.next(3, g.releaseNs(4) + 1);
  EXPECT_EQ(n.index, 5);
  EXPECT_EQ(n.skipped, 1U);
  // Exactly two periods: release 5 still happens on time.
  n = g.next(3, g.releaseNs(5));
  EXPECT_EQ(n.index, 5);
  EXPECT_EQ(n.skipped, 1U);
}

}  // namespace
}  // namespace aerobat::middleware
