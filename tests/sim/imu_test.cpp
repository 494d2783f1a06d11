#include "aerobat/sim/imu_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace aerobat::sim {
namespace {

struct Stats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d sd = Eigen::Vector3d::Zero();
};

/// Statistics of measured minus true, accel (first) and gyro (second), over n samples.
std::pair<Stats, Stats> sampleStats(ImuModel& imu, int n, const Eigen::Vector3d& f, const Eigen::Vector3d& w) {
  Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sa2 = sa, sg = sa, sg2 = sa;
  for (int i = 0; i < n; ++i) {
    const core::ImuSample s = imu.measure(i * 10'000'000LL, f, w);
    const Eigen::Vector3d ea = s.accel_B - f;
    const Eigen::Vector3d eg = s.gyro_B - w;
    sa += ea;
    sa2 += ea.cwiseProduct(ea);
    sg += eg;
    sg2 += eg.cwiseProduct(eg);
  }
  Stats a, g;
  a.mean = sa / n;
  g.mean = sg / n;
  a.sd = (sa2 / n - a.mean.cwiseProduct(a.mean)).cwiseSqrt();
  g.sd = (sg2 / n - g.mean.cwiseProduct(g.mean)).cwiseSqrt();
  return {a, g};
}

TEST(ImuModel, DefaultsFollowTheThesis) {
  const ImuOptions o;
  EXPECT_EQ(o.accel_noise_sigma, 1.0);
  EXPECT_EQ(o.gyro_noise_sigma, 0.1);
  EXPECT_EQ(o.accel_bias, Eigen::Vector3d::Constant(0.1));
  EXPECT_EQ(o.gyro_bias, Eigen::Vector3d::Constant(0.01));
  EXPECT_EQ(o.rate_hz, 100.0);
}

TEST(ImuModel, NoiseAndBiasMatchTheConfiguration) {
  const ImuOptions o;
  ImuModel imu(o, 2024);
  const int n = 20000;
  const Eigen::Vector3d f(0.3, -0.2, 9.81);
  const Eigen::Vector3d w(0.1, 0.0, -0.05);
  const auto [a, g] = sampleStats(imu, n, f, w);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.mean[i], o.accel_bias[i], 4.0 * o.accel_noise_sigma / std::sqrt(n));
    EXPECT_NEAR(g.mean[i], o.gyro_bias[i], 4.0 * o.gyro_noise_sigma / std::sqrt(n));
    EXPECT_NEAR(a.sd[i], o.accel_noise_sigma, 0.03 * o.accel_noise_sigma);
    EXPECT_NEAR(g.sd[i], o.gyro_noise_sigma, 0.03 * o.gyro_noise_sigma);
  }
  EXPECT_EQ(imu.accelBias(), o.accel_bias);
  EXPECT_EQ(imu.gyroBias(), o.gyro_bias);
}

TEST(ImuModel, AxesAreIndependent) {
  ImuModel imu(ImuOptions{}, 7);
  const int n = 20000;
  double cxy = 0, cxz = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d e = imu.measure(i, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).accel_B - imu.accelBias();
    cxy += e.x() * e.y();
    cxz += e.x() * e.z();
  }
  EXPECT_NEAR(cxy / n, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(cxz / n, 0.0, 4.0 / std::sqrt(n));
}

TEST(ImuModel, RandomBiasSignKeepsMagnitudeAndVariesWithSeed) {
  ImuOptions o;
  o.random_bias_sign = true;
  o.accel_bias = {0.1, 0.2, 0.3};
  int negative = 0, positive = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    ImuModel imu(o, seed);
    ImuModel again(o, seed);
    EXPECT_EQ(imu.accelBias(), again.accelBias());
    EXPECT_EQ(imu.accelBias().cwiseAbs(), o.accel_bias);
    EXPECT_EQ(imu.gyroBias().cwiseAbs(), o.gyro_bias);
    for (int i = 0; i < 3; ++i) (imu.accelBias()[i] < 0 ? negative : positive)++;
  }
  EXPECT_GT(negative, 10);
  EXPECT_GT(positive, 10);
  // With random signs the sample mean still sits at the drawn bias.
  ImuModel imu(o, 3);
  const auto [a, g] = sampleStats(imu, 20000, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.mean[i], imu.accelBias()[i], 4.0 / std::sqrt(20000.0));
}

TEST(ImuModel, StampsAndDeterminism) {
  ImuModel a(ImuOptions{}, 11), b(ImuOptions{}, 11), c(ImuOptions{}, 12);
  const core::ImuSample s0 = a.measure(5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const core::ImuSample s1 = a.measure(15, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(s0.header.t_sample_ns, 5);
  EXPECT_EQ(s1.header.seq, s0.header.seq + 1);
  const core::ImuSample t0 = b.measure(5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(s0.accel_B, t0.accel_B);
  EXPECT_EQ(s0.gyro_B, t0.gyro_B);
  EXPECT_NE(s0.accel_B, c.measure(5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).accel_B);
}

TEST(ImuOptions, FromConfigValidates) {
  const auto cfg = core::ConfigNode::parse(
      "imu: {rate_hz: 200, accel_noise_sigma: 0.5, accel_bias: [0.1, -0.2, 0.3], gyro_bias: 0.02, bias_sign: random}",
      "m.yaml");
  const ImuOptions o = ImuOptions::fromConfig(cfg.child("imu"));
  EXPECT_EQ(o.rate_hz, 200.0);
  EXPECT_EQ(o.accel_noise_sigma, 0.5);
  EXPECT_EQ(o.accel_bias, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(o.gyro_bias, Eigen::Vector3d::Constant(0.02));
  EXPECT_EQ(o.gyro_noise_sigma, 0.1);
  EXPECT_TRUE(o.random_bias_sign);
  EXPECT_NE(o.describe().find("200 Hz"), std::string::npos);
  cfg.rejectUnknownKeys();  // every key was read
  auto expectError = [](const std::string& yaml, const std::string& fragment) {
    try {
      (void)ImuOptions::fromConfig(core::ConfigNode::parse(yaml, "m.yaml").child("imu"));
      ADD_FAILURE() << yaml;
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectError("imu: {accel_noise_sigma: -1}", "m.yaml: imu.accel_noise_sigma");
  expectError("imu: {gyro_bias: [0.1, 0.2]}", "imu.gyro_bias");
  expectError("imu: {accel_bias: 1000}", "imu.accel_bias");
  expectError("imu: {bias_sign: maybe}", "imu.bias_sign");
  expectError("imu: {rate_hz: 0}", "imu.rate_hz");
}

}  // namespace
}  // namespace aerobat::sim
