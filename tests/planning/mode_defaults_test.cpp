// planning::applyModeDefaults and defaultPredictionS: the planner defaults that depend on the
// mission's modes, applied only where the planner block is silent.
#include <gtest/gtest.h>

#include "aerobat/planning/mode_defaults.hpp"

namespace aerobat::planning {
namespace {

core::ConfigNode planner(const std::string& yaml) { return core::ConfigNode::parse(yaml, "test"); }

TEST(ModeDefaults, ObservedMapsRegrowTheRrtAndStereoColdStarts) {
  NmpcOptions o;
  applyModeDefaults(o, planner("{}"), core::MapMode::kObserved, core::SensorKind::kStereo);
  EXPECT_EQ(o.rrt_attempts, 8);
  EXPECT_DOUBLE_EQ(o.rrt_unknown_weight, 2.0);
  EXPECT_FALSE(o.reuse_rrt_path);
  EXPECT_EQ(o.transcription.max_iterations, 32);
  EXPECT_FALSE(o.transcription.warm_start);
  NmpcOptions lidar;
  applyModeDefaults(lidar, planner("{}"), core::MapMode::kObserved, core::SensorKind::kLidar);
  EXPECT_TRUE(lidar.transcription.warm_start);
}

TEST(ModeDefaults, TheMissionsOwnKeysWinAndKnownMapsHaveNoKnownSpaceField) {
  NmpcOptions o;
  o.rrt_attempts = 3;  // as NmpcOptions::fromConfig read it from the block below
  o.transcription.warm_start = true;
  applyModeDefaults(o, planner("{rrt_attempts: 3, warm_start: true}"), core::MapMode::kObserved,
                    core::SensorKind::kStereo);
  EXPECT_EQ(o.rrt_attempts, 3);
  EXPECT_TRUE(o.transcription.warm_start);
  NmpcOptions known;
  known.known_space = true;
  const NmpcOptions before = known;
  applyModeDefaults(known, planner("{}"), core::MapMode::kKnown, core::SensorKind::kStereo);
  EXPECT_FALSE(known.known_space);
  EXPECT_EQ(known.rrt_attempts, before.rrt_attempts);
  EXPECT_EQ(known.transcription.max_iterations, before.transcription.max_iterations);
}

TEST(ModeDefaults, OnlyFrontierPredictionPredictsByDefault) {
  EXPECT_DOUBLE_EQ(defaultPredictionS(HorizonMethod::kFrontierPrediction), 0.1);
  EXPECT_DOUBLE_EQ(defaultPredictionS(HorizonMethod::kFrontierMidpoint), 0.0);
  EXPECT_DOUBLE_EQ(defaultPredictionS(HorizonMethod::kTime), 0.0);
}

}  // namespace
}  // namespace aerobat::planning
