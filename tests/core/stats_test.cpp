// core/stats.hpp: the one definition of each statistic the outputs report.
#include "aerobat/core/stats.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace aerobat::core {
namespace {

TEST(Stats, MeanAndMedian) {
  EXPECT_EQ(mean({}), 0.0);
  EXPECT_DOUBLE_EQ(mean({1.0, 2.0, 6.0}), 3.0);
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
}

// The values numpy.percentile(v, 100 q) gives (method "linear").
TEST(Stats, PercentileInterpolatesLinearlyBetweenRanks) {
  const std::vector<double> v{15.0, 20.0, 35.0, 40.0, 50.0};
  EXPECT_EQ(percentile(v, 0.0), 15.0);
  EXPECT_EQ(percentile(v, 1.0), 50.0);
  EXPECT_EQ(percentile(v, 0.5), 35.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.4), 29.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 49.6);
  EXPECT_EQ(percentile({7.0}, 0.99), 7.0);
  EXPECT_EQ(percentile({}, 0.5), 0.0);
  // Order of the input does not matter.
  EXPECT_DOUBLE_EQ(percentile({50.0, 15.0, 40.0, 20.0, 35.0}, 0.4), 29.0);
}

TEST(Stats, NearestRankPercentileIsOneOfTheValues) {
  const std::vector<std::int64_t> v{40, 10, 30, 20};
  EXPECT_EQ(nearestRankPercentile(v, 0.0), 10.0);
  EXPECT_EQ(nearestRankPercentile(v, 0.5), 30.0);  // rank round(1.5) = 2
  EXPECT_EQ(nearestRankPercentile(v, 0.99), 40.0);
  EXPECT_EQ(nearestRankPercentile(v, 2.0), 40.0);  // q clamped
  EXPECT_EQ(nearestRankPercentile(v, -1.0), 10.0);
  EXPECT_TRUE(std::isnan(nearestRankPercentile(std::vector<std::int64_t>{}, 0.5)));
}

TEST(Stats, WilsonIntervalOfASuccessRate) {
  const auto [lo, hi] = wilsonInterval(48, 50);
  EXPECT_NEAR(lo, 0.8654, 1e-3);
  EXPECT_NEAR(hi, 0.9890, 1e-3);
  const auto [lo_all, hi_all] = wilsonInterval(10, 10);
  EXPECT_NEAR(lo_all, 0.7225, 1e-3);
  EXPECT_DOUBLE_EQ(hi_all, 1.0);
  const auto [lo_half, hi_half] = wilsonInterval(5, 10);
  EXPECT_NEAR(0.5 * (lo_half + hi_half), 0.5, 1e-12);  // symmetric about 1/2
  EXPECT_EQ(wilsonInterval(0, 0), (std::pair<double, double>{0.0, 1.0}));
}

}  // namespace
}  // namespace aerobat::core
