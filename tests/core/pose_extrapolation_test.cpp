// core::extrapolatePose: constant body velocity and yaw rate over a short time.
#include <gtest/gtest.h>

#include <numbers>

#include "aerobat/core/pose_extrapolation.hpp"

namespace aerobat::core {
namespace {

TEST(PoseExtrapolation, MovesAlongTheHeadingAndTurnsAtTheYawRate) {
  StateVector x = StateVector::Zero();
  x[sx::kPos] = 1.0;
  x[sx::kEuler + 2] = 0.5 * std::numbers::pi;  // heading +y
  x[sx::kVel] = 6.0;                           // 6 m/s forward
  x[sx::kOmega + 2] = 1.0;                     // 1 rad/s yaw rate, level
  const PoseYaw p = extrapolatePose(x, 0.01);
  EXPECT_NEAR(p.p_BinW.x(), 1.0, 1e-9);
  EXPECT_NEAR(p.p_BinW.y(), 0.06, 1e-9);
  EXPECT_NEAR(p.yaw, 0.5 * std::numbers::pi + 0.01, 1e-9);
}

TEST(PoseExtrapolation, BankedTurnUsesTheEulerKinematicsAndGoesBackInTime) {
  StateVector x = StateVector::Zero();
  x[sx::kEuler] = 0.3;       // rolled: a pitch rate q turns the heading too
  x[sx::kOmega + 1] = 0.5;   // q
  x[sx::kOmega + 2] = 0.2;   // r
  const double yaw_rate = 0.5 * std::sin(0.3) + 0.2 * std::cos(0.3);
  EXPECT_NEAR(extrapolatePose(x, 0.1).yaw, 0.1 * yaw_rate, 1e-12);
  EXPECT_NEAR(extrapolatePose(x, -0.1).yaw, -0.1 * yaw_rate, 1e-12);
  EXPECT_EQ(extrapolatePose(x, 0.0).p_BinW, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace aerobat::core
