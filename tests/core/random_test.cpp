#include "aerobat/core/random.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace aerobat::core {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs |= (x != c.normal());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, StreamsAreIndependentOfEachOther) {
  Rng imu = Rng::stream(5, "imu");
  Rng rrt = Rng::stream(5, "rrt");
  Rng imu2 = Rng::stream(5, "imu");
  (void)rrt.next();
  EXPECT_EQ(imu.next(), imu2.next());
  EXPECT_NE(Rng::stream(5, "imu").next(), Rng::stream(5, "rrt").next());
}

TEST(Rng, NormalMomentsAndUniformRange) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(2.0, 3.0);
    sum += x;
    sum_sq += x * x;
    const double u = rng.uniform(-1.0, 1.0);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 1.0);
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 2.0, 4 * 3.0 / std::sqrt(n));
  EXPECT_NEAR(sd, 3.0, 0.03);
}

}  // namespace
}  // namespace aerobat::core
