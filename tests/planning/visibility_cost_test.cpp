// The visibility cost of thesis eq. 5.1 and its least-squares form: values, the identity
// ½r² = w(1 − σ), and Jet gradients against central finite differences at the awkward points
// (θ = 0, θ_max ± ε, behind the camera, feature at the camera).
#include "aerobat/planning/visibility_cost.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"

namespace aerobat::planning {
namespace {

namespace sx = core::sx;
using Jet4 = ceres::Jet<double, 4>;
using Pose = std::array<double, 4>;  // x, y, z, yaw

VisibilityOptions opts(double weight = 1.0, double theta_max = 0.75) {
  VisibilityOptions o;
  o.enabled = true;
  o.weight = weight;
  o.theta_max_rad = theta_max;
  return o;
}

double sigmaAt(const Pose& q, const Eigen::Vector3d& l, const VisibilityShape& s) {
  return visibility(q.data(), q[3], l, s);
}
double residualAt(const Pose& q, const Eigen::Vector3d& l, const VisibilityShape& s) {
  return visibilityResidual(q.data(), q[3], l, s);
}

/// A feature at distance d from a camera at the origin looking along +x, at angle θ from the
/// axis, in the direction φ about it (φ = 0: to the left, φ = π/2: up).
Eigen::Vector3d featureAt(double theta, double phi = 0.0, double d = 5.0) {
  return d * Eigen::Vector3d(std::cos(theta), std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi));
}

struct Gradients {
  std::array<double, 4> jet{};
  std::array<double, 4> fd{};
  double value = 0.0;
};

/// Jet gradient and central differences (step h) of σ (residual = false) or r over (x, y, z, ψ).
Gradients gradients(const Pose& q, const Eigen::Vector3d& l, const VisibilityShape& s, bool residual, double h) {
  std::array<Jet4, 3> p;
  for (int i = 0; i < 3; ++i) p[static_cast<std::size_t>(i)] = Jet4(q[static_cast<std::size_t>(i)], i);
  const Jet4 yaw(q[3], 3);
  const Jet4 v = residual ? visibilityResidual(p.data(), yaw, l, s) : visibility(p.data(), yaw, l, s);
  Gradients g;
  g.value = v.a;
  for (std::size_t i = 0; i < 4; ++i) {
    g.jet[i] = v.v[static_cast<Eigen::Index>(i)];
    Pose plus = q;
    Pose minus = q;
    plus[i] += h;
    minus[i] -= h;
    const double fp = residual ? residualAt(plus, l, s) : sigmaAt(plus, l, s);
    const double fm = residual ? residualAt(minus, l, s) : sigmaAt(minus, l, s);
    g.fd[i] = (fp - fm) / (2.0 * h);
  }
  return g;
}

void expectGradientsMatch(const Pose& q, const Eigen::Vector3d& l, const VisibilityShape& s, const std::string& where,
                          double h = 1e-7) {
  for (const bool residual : {false, true}) {
    const Gradients g = gradients(q, l, s, residual, h);
    EXPECT_TRUE(std::isfinite(g.value)) << where;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isfinite(g.jet[i])) << where << (residual ? " r" : " sigma") << " d/dq" << i;
      EXPECT_NEAR(g.jet[i], g.fd[i], 1e-6 + 1e-5 * std::abs(g.fd[i]))
          << where << (residual ? " r" : " sigma") << " d/dq" << i;
    }
  }
}

TEST(Visibility, OneOnTheAxisZeroAtThetaMaxAndBehind) {
  const VisibilityShape s = VisibilityShape::from(opts());
  const Pose q{0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(sigmaAt(q, featureAt(0.0), s), 1.0);
  EXPECT_NEAR(sigmaAt(q, featureAt(0.75), s), 0.0, 1e-12);
  EXPECT_NEAR(sigmaAt(q, featureAt(0.75 - 1e-9), s), 0.0, 1e-12);
  EXPECT_EQ(sigmaAt(q, featureAt(0.75 + 1e-9), s), 0.0);
  EXPECT_EQ(sigmaAt(q, featureAt(std::numbers::pi), s), 0.0);
  EXPECT_EQ(sigmaAt(q, featureAt(2.0, 0.3), s), 0.0);
  // Halfway to θ_max: ½(cos(π/2) + 1).
  EXPECT_NEAR(sigmaAt(q, featureAt(0.375), s), 0.5, 1e-12);
}

TEST(Visibility, FollowsPositionAndYaw) {
  const VisibilityShape s = VisibilityShape::from(opts());
  const Eigen::Vector3d l(10.0, 7.0, 1.5);
  const double yaw = std::atan2(7.0 - 3.0, 10.0 - 4.0);
  EXPECT_NEAR(sigmaAt({4.0, 3.0, 1.5, yaw}, l, s), 1.0, 1e-12);
  EXPECT_NEAR(sigmaAt({4.0, 3.0, 1.5, yaw + 2.0 * std::numbers::pi}, l, s), 1.0, 1e-12);
  EXPECT_EQ(sigmaAt({4.0, 3.0, 1.5, yaw + std::numbers::pi}, l, s), 0.0);
  EXPECT_LT(sigmaAt({4.0, 3.0, 1.5, yaw + 0.3}, l, s), 1.0);
}

TEST(Visibility, SymmetricLeftRightAndUpDown) {
  const VisibilityShape s = VisibilityShape::from(opts());
  const double yaw = 0.7;
  const Pose q{1.0, -2.0, 1.2, yaw};
  const Eigen::Vector3d fwd(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d p(q[0], q[1], q[2]);
  for (const double off : {0.5, 1.5, 3.0}) {
    const double sl = sigmaAt(q, p + 5.0 * fwd + off * left, s);
    EXPECT_GT(sl, 0.0);
    EXPECT_NEAR(sl, sigmaAt(q, p + 5.0 * fwd - off * left, s), 1e-12);
    EXPECT_NEAR(sl, sigmaAt(q, p + 5.0 * fwd + off * up, s), 1e-12);
    EXPECT_NEAR(sl, sigmaAt(q, p + 5.0 * fwd - off * up, s), 1e-12);
  }
}

TEST(Visibility, LeastSquaresFormIsWeightTimesOneMinusSigma) {
  for (const double w : {0.3, 1.0, 2.5}) {
    const VisibilityShape s = VisibilityShape::from(opts(w, 0.6));
    const Pose q{0.5, 0.2, 1.4, -0.4};
    for (double theta = 0.0; theta <= std::numbers::pi; theta += 0.05) {
      for (const double phi : {0.0, 1.0, 2.5}) {
        const Eigen::Vector3d l = Eigen::Vector3d(q[0], q[1], q[2]) +
                                  Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitZ()) * featureAt(theta, phi, 3.0);
        const double r = residualAt(q, l, s);
        EXPECT_NEAR(0.5 * r * r, w * (1.0 - sigmaAt(q, l, s)), 1e-12) << "theta " << theta << " w " << w;
      }
    }
  }
}

TEST(Visibility, FeatureAtTheCameraIsUnseenAndFinite) {
  const VisibilityShape s = VisibilityShape::from(opts(2.0));
  const Pose q{3.0, 4.0, 1.5, 0.2};
  for (const double d : {0.0, 1e-12, 1e-6, 0.5e-3}) {
    const Eigen::Vector3d l(q[0] + d, q[1], q[2]);
    EXPECT_EQ(sigmaAt(q, l, s), 0.0) << d;
    EXPECT_DOUBLE_EQ(residualAt(q, l, s), std::sqrt(4.0)) << d;
    const Gradients g = gradients(q, l, s, true, 1e-9);
    for (const double v : g.jet) EXPECT_EQ(v, 0.0) << d;
  }
}

TEST(Visibility, JetGradientMatchesCentralDifferences) {
  const VisibilityShape s = VisibilityShape::from(opts(1.5));
  const Pose origin{0, 0, 0, 0};
  // θ = 0 exactly: σ is flat there and r is symmetric, so both gradients are zero.
  expectGradientsMatch(origin, featureAt(0.0), s, "theta 0");
  const Gradients g0 = gradients(origin, featureAt(0.0), s, true, 1e-7);
  for (const double v : g0.jet) EXPECT_EQ(v, 0.0);
  for (const double eps : {1e-3, 1e-5}) {
    expectGradientsMatch(origin, featureAt(0.75 - eps, 0.4), s, "theta_max - " + std::to_string(eps));
    expectGradientsMatch(origin, featureAt(0.75 + eps, 0.4), s, "theta_max + " + std::to_string(eps));
  }
  expectGradientsMatch(origin, featureAt(std::numbers::pi), s, "straight behind");
  expectGradientsMatch(origin, featureAt(2.5, 1.0), s, "behind");
  expectGradientsMatch(origin, featureAt(0.3, 2.0), s, "inside");
  expectGradientsMatch({2.0, -1.0, 1.3, 2.9}, Eigen::Vector3d(-3.0, 0.5, 2.0), s, "general pose");
  // Just beyond the unseen radius (2 mm): large but finite gradients, matched with a small step.
  expectGradientsMatch(origin, featureAt(0.3, 0.5, 2e-3), s, "feature at 2 mm", 1e-9);
}

TEST(Visibility, ResidualNearTheAxisHasTheConesSlope) {
  // r ≈ √(2w) (a/2) θ is a cone about the axis; its gradient there is finite with magnitude
  // √(2w) (a/2) / ‖c‖ in position (σ's gradient vanishes).
  const VisibilityOptions o = opts(1.5);
  const VisibilityShape s = VisibilityShape::from(o);
  const Eigen::Vector3d l = featureAt(1e-9, 0.3, 4.0);
  const Gradients g = gradients({0, 0, 0, 0}, l, s, true, 1e-7);
  const double slope = std::hypot(g.jet[0], g.jet[1], g.jet[2]);
  EXPECT_NEAR(slope, s.sqrt_2w * 0.5 * s.a / 4.0, 1e-6);
  const Gradients gs = gradients({0, 0, 0, 0}, l, s, false, 1e-7);
  for (const double v : gs.jet) EXPECT_NEAR(v, 0.0, 1e-8);
}

TEST(VisibilityCost, CostFunctionOnTheKnotBlockReadsPositionAndYawOnly) {
  const VisibilityOptions o = opts(2.0);
  const std::vector<Eigen::Vector3d> features = {{6, 0.5, 1.2}, {5, -1, 2}, {-3, 0, 1}, {8, 4, 1.5}};
  std::unique_ptr<ceres::CostFunction> f(
      VisibilityCost::makeCostFunction(features, o, core::kStateDim + core::kInputDim));
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(f->num_residuals(), 4);
  Eigen::Matrix<double, core::kStateDim + core::kInputDim, 1> z = Eigen::Matrix<double, 20, 1>::Constant(0.1);
  z.segment<3>(sx::kPos) << 0.5, 0.2, 1.4;
  z[sx::kEuler + 2] = 0.15;
  const double* params[] = {z.data()};
  Eigen::Vector4d r;
  Eigen::Matrix<double, 4, 20, Eigen::RowMajor> jac;
  double* jacs[] = {jac.data()};
  ASSERT_TRUE(f->Evaluate(params, r.data(), jacs));
  const VisibilityCost cost(features, o);
  const Pose q{z[0], z[1], z[2], z[sx::kEuler + 2]};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(r[i], residualAt(q, features[static_cast<std::size_t>(i)], cost.shape()));
    for (int c = 0; c < 20; ++c) {
      const bool used = c < 3 || c == sx::kEuler + 2;
      if (!used) {
        EXPECT_EQ(jac(i, c), 0.0) << i << "," << c;
      }
    }
  }
  // ½Σr² = w Σ(1 − σ) at the same state.
  EXPECT_NEAR(0.5 * r.squaredNorm(), o.weight * (4.0 - cost.visibilitySum(z.head<core::kStateDim>())), 1e-12);
}

TEST(VisibilityCost, KeepsAtMostMaxFeaturesAndRefusesEmptyOrOddBlocks) {
  VisibilityOptions o = opts();
  o.max_features = 3;
  const std::vector<Eigen::Vector3d> five(5, Eigen::Vector3d(5, 0, 1));
  const VisibilityCost cost(five, o);
  EXPECT_EQ(cost.numResiduals(), 3);
  core::StateVector x = core::StateVector::Zero();
  x[2] = 1.0;
  EXPECT_NEAR(cost.visibilitySum(x), 3.0, 1e-12);
  EXPECT_EQ(VisibilityCost::makeCostFunction({}, o, core::kStateDim), nullptr);
  EXPECT_THROW((void)VisibilityCost::makeCostFunction(five, o, 7), std::invalid_argument);
  std::unique_ptr<ceres::CostFunction> f(VisibilityCost::makeCostFunction(five, o, core::kStateDim));
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->num_residuals(), 3);
}

core::ConfigNode planner(const std::string& yaml) {
  return core::ConfigNode::parse(yaml, "mission.yaml").child("planner");
}

std::string errorOf(const std::string& yaml) {
  try {
    (void)VisibilityOptions::fromConfig(planner(yaml));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(VisibilityOptions, DefaultsAreOffAndTheIssueFigures) {
  const VisibilityOptions o = VisibilityOptions::fromConfig(planner("planner: {rate_hz: 5}"));
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.weight, 1.0);
  EXPECT_EQ(o.theta_max_rad, 0.75);
  EXPECT_EQ(o.window_s, 0.2);
  EXPECT_EQ(o.max_features, 64);
  EXPECT_EQ(o.max_iterations, 15);
  EXPECT_EQ(o.max_ms, 20.0);
  EXPECT_EQ(o.speed_band_mps, 0.25);
  EXPECT_NO_THROW(o.validate());
  EXPECT_NE(o.describe().find("off"), std::string::npos);
}

TEST(VisibilityOptions, ReadsTheGroupAndTheShorthand) {
  const VisibilityOptions g = VisibilityOptions::fromConfig(planner(
      "planner: {visibility: {enabled: true, weight: 3, theta_max_rad: 0.5, window_s: 0.5, max_features: 10, "
      "max_iterations: 5, max_ms: 0, speed_band_mps: 0}}"));
  EXPECT_TRUE(g.enabled);
  EXPECT_EQ(g.weight, 3.0);
  EXPECT_EQ(g.theta_max_rad, 0.5);
  EXPECT_EQ(g.window_s, 0.5);
  EXPECT_EQ(g.max_features, 10);
  EXPECT_EQ(g.max_iterations, 5);
  EXPECT_EQ(g.max_ms, 0.0);
  EXPECT_EQ(g.speed_band_mps, 0.0);
  EXPECT_NE(g.describe().find("weight 3"), std::string::npos);
  EXPECT_NE(g.describe().find("timing hold off"), std::string::npos);
  const VisibilityOptions s = VisibilityOptions::fromConfig(planner("planner: {visibility_cost: 2.5}"));
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.weight, 2.5);
  EXPECT_EQ(s.theta_max_rad, 0.75);
  const VisibilityOptions off = VisibilityOptions::fromConfig(planner("planner: {visibility_cost: 0}"));
  EXPECT_FALSE(off.enabled);
}

TEST(VisibilityOptions, RejectsBadValuesNamingFileAndKey) {
  const std::string both = errorOf("planner: {visibility_cost: 1, visibility: {enabled: true}}");
  EXPECT_NE(both.find("mission.yaml: planner.visibility_cost"), std::string::npos) << both;
  EXPECT_NE(both.find("planner.visibility "), std::string::npos) << both;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"planner: {visibility_cost: -1}", "planner.visibility_cost"},
      {"planner: {visibility_cost: yes}", "planner.visibility_cost"},
      {"planner: {visibility: {weight: 0}}", "planner.visibility.weight"},
      {"planner: {visibility: {theta_max_rad: 0}}", "planner.visibility.theta_max_rad"},
      {"planner: {visibility: {theta_max_rad: 3.5}}", "planner.visibility.theta_max_rad"},
      {"planner: {visibility: {window_s: -0.1}}", "planner.visibility.window_s"},
      {"planner: {visibility: {max_features: 0}}", "planner.visibility.max_features"},
      {"planner: {visibility: {max_iterations: -1}}", "planner.visibility.max_iterations"},
      {"planner: {visibility: {speed_band_mps: -0.1}}", "planner.visibility.speed_band_mps"},
      {"planner: {visibility: {max_ms: -1}}", "planner.visibility.max_ms"},
      {"planner: {visibility: {enabled: maybe}}", "planner.visibility.enabled"},
      {"planner: {visibility: 1}", "planner.visibility"},
  };
  for (const auto& [yaml, key] : bad) {
    const std::string msg = errorOf(yaml);
    EXPECT_NE(msg.find("mission.yaml: " + key), std::string::npos) << yaml << " -> " << msg;
  }
}

TEST(VisibilityOptions, UnknownKeyInTheGroupIsRejected) {
  const core::ConfigNode root = core::ConfigNode::parse("planner: {visibility: {enabled: true, wieght: 2}}", "m.yaml");
  (void)VisibilityOptions::fromConfig(root.child("planner"));
  EXPECT_THROW(root.rejectUnknownKeys(), core::ConfigError);
}

TEST(VisibilityOptions, ValidateChecksOptionsBuiltInCode) {
  VisibilityOptions o;
  o.theta_max_rad = 0.0;
  EXPECT_THROW(o.validate(), core::ConfigError);
  o = VisibilityOptions{};
  o.weight = -1.0;
  EXPECT_THROW(o.validate(), core::ConfigError);
  o = VisibilityOptions{};
  o.max_features = 0;
  EXPECT_THROW(o.validate(), core::ConfigError);
  o = VisibilityOptions{};
  o.max_iterations = -1;
  EXPECT_THROW(o.validate(), core::ConfigError);
  o = VisibilityOptions{};
  o.speed_band_mps = -1.0;
  EXPECT_THROW(o.validate(), core::ConfigError);
}

}  // namespace
}  // namespace aerobat::planning
