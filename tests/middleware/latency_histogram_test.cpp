// LatencyHistogram: bucket layout bounds and percentile accuracy.
#include "aerobat/middleware/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "aerobat/core/random.hpp"

namespace aerobat::middleware {
namespace {

using core::TimeNs;

TEST(LatencyHistogram, BucketsAreContiguousAndNarrow) {
  // Every bucket starts where the previous one ended, and is at most 1/32 of its value wide.
  for (std::size_t i = 1; i < LatencyHistogram::kBucketCount; ++i) {
    ASSERT_EQ(LatencyHistogram::bucketLowNs(i),
              LatencyHistogram::bucketLowNs(i - 1) + LatencyHistogram::bucketWidthNs(i - 1))
        << "bucket " << i;
    if (LatencyHistogram::bucketLowNs(i) >= 64) {
      ASSERT_LE(static_cast<double>(LatencyHistogram::bucketWidthNs(i)) /
                    static_cast<double>(LatencyHistogram::bucketLowNs(i)),
                1.0 / 32.0 + 1e-12);
    }
  }
}

TEST(LatencyHistogram, ValuesFallInTheirBucket) {
  core::Rng rng(1);
  for (int k = 0; k < 100000; ++k) {
    const auto v = static_cast<TimeNs>(std::exp(rng.uniform(0.0, std::log(1e10))));
    const std::size_t i = LatencyHistogram::bucketIndex(v);
    ASSERT_LT(i, LatencyHistogram::kBucketCount);
    ASSERT_LE(LatencyHistogram::bucketLowNs(i), v);
    ASSERT_LT(v, LatencyHistogram::bucketLowNs(i) + LatencyHistogram::bucketWidthNs(i));
  }
}

TEST(LatencyHistogram, EmptyReportsZero) {
  const auto h = std::make_unique<LatencyHistogram>();
  EXPECT_EQ(h->count(), 0U);
  EXPECT_EQ(h->percentileNs(0.5), 0);
  EXPECT_EQ(h->maxNs(), 0);
}

TEST(LatencyHistogram, PercentilesWithinThreePercentFromMicrosecondsToSeconds) {
  core::Rng rng(7);
  std::vector<TimeNs> values;
  const auto h = std::make_unique<LatencyHistogram>();
  for (int k = 0; k < 20000; ++k) {
    const auto v = static_cast<TimeNs>(std::exp(rng.uniform(std::log(1e3), std::log(1e10))));  // 1 us .. 10 s
    values.push_back(v);
    h->record(v);
  }
  std::sort(values.begin(), values.end());
  EXPECT_EQ(h->count(), values.size());
  EXPECT_EQ(h->maxNs(), values.back());
  for (const double q : {0.01, 0.1, 0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
    const auto exact = static_cast<double>(values[rank]);
    const auto got = static_cast<double>(h->percentileNs(q));
    EXPECT_NEAR(got, exact, 0.03 * exact) << "q = " << q;
  }
}

TEST(LatencyHistogram, ClampsOutOfRangeValues) {
  const auto h = std::make_unique<LatencyHistogram>();
  h->record(-5);
  h->record(100 * core::kNsPerSec);
  EXPECT_EQ(h->count(), 2U);
  EXPECT_EQ(h->maxNs(), LatencyHistogram::kMaxNs);
  EXPECT_EQ(h->percentileNs(0.0), 0);
  EXPECT_LE(h->percentileNs(1.0), LatencyHistogram::kMaxNs);
}

TEST(LatencyHistogram, PercentileNeverExceedsMax) {
  const auto h = std::make_unique<LatencyHistogram>();
  for (int i = 0; i < 10; ++i) h->record(1'000'000);
  EXPECT_LE(h->percentileNs(0.99), 1'000'000);
  EXPECT_NEAR(static_cast<double>(h->percentileNs(0.5)), 1e6, 0.016 * 1e6);
}

}  // namespace
}  // namespace aerobat::middleware
