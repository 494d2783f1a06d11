// The monitor's per-topic accounting: rate, latency percentiles, seq gaps.
#include <cmath>

#include <gtest/gtest.h>

#include "aerobat/apps/topic_meter.hpp"

namespace aerobat::apps {
namespace {

TEST(TopicMeter, CountsGapsAndReordering) {
  TopicMeter m;
  for (std::uint64_t s : {1, 2, 3, 6, 7, 5, 8}) m.onSample(s, 0, 1000);
  EXPECT_EQ(m.received(), 7u);
  EXPECT_EQ(m.dropped(), 2u);  // 4 and 5 missing when 6 arrived; a late 5 is out of order
  EXPECT_EQ(m.outOfOrder(), 1u);
  EXPECT_EQ(m.lastSeq(), 8u);
}

TEST(TopicMeter, PublisherRestartResetsTheSequence) {
  TopicMeter m;
  for (std::uint64_t s : {1, 2, 3, 1, 2}) m.onSample(s, 0, 0);
  EXPECT_EQ(m.dropped(), 0u);
  EXPECT_EQ(m.outOfOrder(), 0u);
}

TEST(TopicMeter, RateAndLatencyPercentiles) {
  TopicMeter m;
  // 101 samples 10 ms apart, latency i µs.
  for (int i = 0; i <= 100; ++i) m.onSample(static_cast<std::uint64_t>(i + 1), i * 10'000'000LL, i * 10'000'000LL + i * 1000);
  EXPECT_NEAR(m.meanRateHz(), 100.0 / 1.0001, 1e-9);  // receive span 1 s + 100 µs of latency
  EXPECT_NEAR(m.latencyUs(0.5, true), 50.0, 1e-9);
  EXPECT_NEAR(m.latencyUs(0.99, true), 99.0, 1e-9);
  EXPECT_NEAR(m.windowRateHz(1.0), 101.0, 1e-9);
  m.resetWindow();
  EXPECT_TRUE(std::isnan(m.latencyUs(0.5, false)));
  EXPECT_NEAR(m.latencyUs(0.5, true), 50.0, 1e-9);
}

TEST(TopicMeter, AMonitorJoiningLateCountsDropsFromTheFirstSeqItSees) {
  TopicMeter m;
  for (std::uint64_t s : {300, 301, 303, 304}) m.onSample(s, 0, 1000);
  EXPECT_EQ(m.dropped(), 1u);  // 302 only: 1 to 299 went by before the monitor joined
  EXPECT_EQ(m.outOfOrder(), 0u);
  EXPECT_EQ(m.lastSeq(), 304u);
}

TEST(TopicMeter, SamplesPublishedBeforeTheJoinAreCountedButAreNoLatency) {
  const core::TimeNs t_join = 5'000'000'000;
  TopicMeter m(t_join);
  // A transient-local sample published 0.9 s before the join, delivered on joining.
  m.onSample(7, t_join - 900'000'000, t_join + 1'000'000);
  EXPECT_EQ(m.received(), 1u);
  EXPECT_TRUE(std::isnan(m.latencyUs(0.99, true)));
  EXPECT_TRUE(std::isnan(m.latencyUs(0.99, false)));
  m.onSample(8, t_join + 100'000'000, t_join + 100'250'000);
  EXPECT_EQ(m.dropped(), 0u);
  EXPECT_NEAR(m.latencyUs(0.99, true), 250.0, 1e-9);
  EXPECT_NEAR(m.latencyUs(0.5, false), 250.0, 1e-9);
}

}  // namespace
}  // namespace aerobat::apps
