#include "aerobat/estimation/estimator_options.hpp"

#include <gtest/gtest.h>

#include "aerobat/estimation/s_ukf_lg.hpp"

namespace aerobat::estimation {
namespace {

EstimatorOptions load(const std::string& yaml) {
  const core::ConfigNode root = core::ConfigNode::parse(yaml, "mission.yaml");
  EstimatorOptions o = EstimatorOptions::fromConfig(root.child("estimation"));
  root.rejectUnknownKeys();
  return o;
}

std::string errorOf(const std::string& yaml) {
  try {
    (void)load(yaml);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorOptions, DefaultsAreValidAndFollowTheThesis) {
  const EstimatorOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_DOUBLE_EQ(o.imu.accel_noise_sigma, 1.0);  // thesis §5.2.2
  EXPECT_DOUBLE_EQ(o.imu.gyro_noise_sigma, 0.1);
  EXPECT_DOUBLE_EQ(o.imu.accel_bias_sigma, 0.1);
  EXPECT_DOUBLE_EQ(o.imu.gyro_bias_sigma, 0.01);
  EXPECT_DOUBLE_EQ(o.updater.chi2_confidence, 0.95);
  EXPECT_EQ(load("estimation: {}\n").window, o.window);
  EXPECT_EQ(o.frame_stride, 1);
  EXPECT_NE(o.describe().find("S-UKF-LG"), std::string::npos);
}

TEST(EstimatorOptions, ReadsTheMissionBlock) {
  const EstimatorOptions o = load(
      "estimation:\n  window: 15\n  frame_stride: 2\n  max_features: 200\n  grid_rows: 5\n  grid_cols: 6\n  chi2_confidence: 0.99\n"
      "  feature_noise_px: 0.7\n  ukf_alpha: 0.01\n  ukf_kappa: 1.0\n  use_ransac: false\n  accel_noise_sigma: 0.5\n");
  EXPECT_EQ(o.window, 15);
  EXPECT_EQ(o.frame_stride, 2);
  EXPECT_NE(o.describe().find("one per 2 frames"), std::string::npos) << o.describe();
  EXPECT_EQ(o.front_end.max_features, 200);
  EXPECT_EQ(o.front_end.grid_rows, 5);
  EXPECT_EQ(o.front_end.grid_cols, 6);
  EXPECT_DOUBLE_EQ(o.updater.chi2_confidence, 0.99);
  EXPECT_DOUBLE_EQ(o.updater.feature_noise_px, 0.7);
  EXPECT_DOUBLE_EQ(o.updater.ukf_alpha, 0.01);
  EXPECT_DOUBLE_EQ(o.updater.ukf_kappa, 1.0);
  EXPECT_FALSE(o.front_end.use_ransac);
  EXPECT_DOUBLE_EQ(o.imu.accel_noise_sigma, 0.5);
}

TEST(EstimatorOptions, ErrorsNameFileKeyAndRange) {
  const std::string e = errorOf("estimation:\n  window: 1\n");
  EXPECT_NE(e.find("mission.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("estimation.window"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed"), std::string::npos) << e;
  EXPECT_NE(errorOf("estimation:\n  chi2_confidence: 1.5\n").find("estimation.chi2_confidence"), std::string::npos);
  EXPECT_NE(errorOf("estimation:\n  feature_noise_px: abc\n").find("feature_noise_px"), std::string::npos);
  const std::string cross = errorOf("estimation:\n  window: 4\n  min_track_length: 6\n");
  EXPECT_NE(cross.find("min_track_length"), std::string::npos) << cross;
  EXPECT_NE(errorOf("estimation:\n  frame_stride: 0\n").find("estimation.frame_stride"), std::string::npos);
  EXPECT_NE(errorOf("estimation:\n  klt_window_px: 10\n").find("odd"), std::string::npos);
  EXPECT_NE(errorOf("estimation:\n  windw: 10\n").find("windw"), std::string::npos);  // unknown key
}

TEST(EstimatorOptions, TheFilterRejectsInvalidOptionsBuiltInCode) {
  EstimatorOptions o;
  o.window = 3;
  o.updater.min_track_length = 5;
  EXPECT_THROW(SUkfLg{o}, core::ConfigError);
}

}  // namespace
}  // namespace aerobat::estimation
