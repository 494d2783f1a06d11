// Clocks: monotonic with an epoch, virtual time set by its owner.
#include "aerobat/middleware/clock.hpp"

#include <gtest/gtest.h>

namespace aerobat::middleware {
namespace {

TEST(MonotonicClock, NeverGoesBackwards) {
  const MonotonicClock clock;
  core::TimeNs prev = clock.now();
  for (int i = 0; i < 10000; ++i) {
    const core::TimeNs t = clock.now();
    ASSERT_GE(t, prev);
    prev = t;
  }
}

TEST(MonotonicClock, EpochShiftsRunTime) {
  MonotonicClock clock;
  const core::TimeNs raw = MonotonicClock::rawNs();
  clock.setEpochNs(raw);
  EXPECT_EQ(clock.epochNs(), raw);
  const core::TimeNs run = clock.now();
  EXPECT_GE(run, 0);
  EXPECT_LT(run, raw);  // far smaller than an absolute stamp
}

TEST(MonotonicClock, IsTheWallClockAlgorithmsAreHanded) {
  MonotonicClock clock;
  clock.setEpochNs(MonotonicClock::rawNs());
  const core::WallClock& wall = clock;
  const core::TimeNs before = clock.now();
  const core::TimeNs t = wall.nowNs();
  const core::TimeNs after = clock.now();
  EXPECT_LE(before, t);  // the same time base as now()
  EXPECT_LE(t, after);
  EXPECT_GE(core::msSince(wall, before), 0.0);
}

TEST(SimClock, ReadsWhatWasSet) {
  SimClock clock;
  EXPECT_EQ(clock.now(), 0);
  clock.set(123'456);
  EXPECT_EQ(clock.now(), 123'456);
  const Clock& base = clock;
  EXPECT_EQ(base.now(), 123'456);
}

}  // namespace
}  // namespace aerobat::middleware
