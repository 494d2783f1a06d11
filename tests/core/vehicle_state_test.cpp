#include "aerobat/core/vehicle_state.hpp"

#include <utility>

#include <gtest/gtest.h>

namespace aerobat::core {
namespace {

/// The views take lvalues only: a view of a temporary would dangle.
template <typename V>
concept HasPositionView = requires(V&& v) { position(std::forward<V>(v)); };
static_assert(HasPositionView<StateVector&>);
static_assert(HasPositionView<const StateVector&>);
static_assert(!HasPositionView<StateVector>);

TEST(VehicleState, ViewsNameTheEntriesOfTheDesignLayout) {
  StateVector x;
  for (int i = 0; i < kStateDim; ++i) x[i] = i;
  const StateVector& c = x;
  EXPECT_EQ(position(c), Eigen::Vector3d(0, 1, 2));
  EXPECT_EQ(euler(c), Eigen::Vector3d(3, 4, 5));
  EXPECT_EQ(roll(c), 3.0);
  EXPECT_EQ(pitch(c), 4.0);
  EXPECT_EQ(yaw(c), 5.0);
  EXPECT_EQ(deflections(c), Eigen::Vector3d(6, 7, 8));
  EXPECT_EQ(thrust(c), 9.0);
  EXPECT_EQ(velocity(c), Eigen::Vector3d(10, 11, 12));
  EXPECT_EQ(bodyRates(c), Eigen::Vector3d(13, 14, 15));
  InputVector u(0.1, 0.2, 0.3, 0.4);
  EXPECT_EQ(surfaceRates(std::as_const(u)), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(throttle(std::as_const(u)), 0.4);
}

TEST(VehicleState, ViewsWriteIntoTheVectorForAnyScalar) {
  StateVec<float> x = StateVec<float>::Zero();
  position(x) = Eigen::Vector3f(1, 2, 3);
  yaw(x) = 0.5F;
  velocity(x).x() = 6.0F;
  bodyRates(x)[2] = -1.0F;
  thrust(x) = 2.0F;
  EXPECT_EQ(x[sx::kPos + 2], 3.0F);
  EXPECT_EQ(x[sx::kEuler + 2], 0.5F);
  EXPECT_EQ(x[sx::kVel], 6.0F);
  EXPECT_EQ(x[sx::kOmega + 2], -1.0F);
  EXPECT_EQ(x[sx::kThrust], 2.0F);
  InputVec<float> u = InputVec<float>::Zero();
  throttle(u) = 0.7F;
  surfaceRates(u)[1] = 0.2F;
  EXPECT_EQ(u[su::kThrottle], 0.7F);
  EXPECT_EQ(u[su::kSurfaceRates + 1], 0.2F);
}

}  // namespace
}  // namespace aerobat::core
