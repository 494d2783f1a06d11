#include "aerobat/estimation/chi_squared.hpp"

#include <gtest/gtest.h>

namespace aerobat::estimation {
namespace {

TEST(ChiSquared, QuantilesMatchTables) {
  // Standard table values (95 % unless noted).
  EXPECT_NEAR(chiSquaredQuantile(0.95, 1), 3.841459, 1e-5);
  EXPECT_NEAR(chiSquaredQuantile(0.95, 2), 5.991465, 1e-5);
  EXPECT_NEAR(chiSquaredQuantile(0.95, 3), 7.814728, 1e-5);
  EXPECT_NEAR(chiSquaredQuantile(0.95, 10), 18.307038, 1e-5);
  EXPECT_NEAR(chiSquaredQuantile(0.95, 45), 61.656233, 1e-4);
  EXPECT_NEAR(chiSquaredQuantile(0.95, 100), 124.342113, 1e-4);
  EXPECT_NEAR(chiSquaredQuantile(0.99, 5), 15.086272, 1e-5);
  EXPECT_NEAR(chiSquaredQuantile(0.5, 4), 3.356694, 1e-5);
}

TEST(ChiSquared, CdfInvertsQuantile) {
  for (int dof : {1, 3, 7, 33, 157}) {
    for (double p : {0.05, 0.5, 0.95, 0.999}) {
      EXPECT_NEAR(chiSquaredCdf(chiSquaredQuantile(p, dof), dof), p, 1e-9) << dof << " " << p;
    }
  }
  EXPECT_DOUBLE_EQ(chiSquaredCdf(0.0, 3), 0.0);
}

TEST(ChiSquared, TableAgreesWithDirectComputationAndExtendsBeyondItsRange) {
  const ChiSquaredTable table(0.95, 20);
  EXPECT_DOUBLE_EQ(table(7), chiSquaredQuantile(0.95, 7));
  EXPECT_NEAR(table(100), 124.342113, 1e-4);  // beyond the table: computed on the fly
}

}  // namespace
}  // namespace aerobat::estimation
