// Mission keys of the estimator: `estimator: ukf` and the `estimation:` block (validated on load,
// unknown keys rejected), and the estimation task's default deadline per estimator.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/core/config.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;
using test::hallway;

/// The ConfigError message of loading the hallway with `sets`, or "" when it loads.
std::string loadError(const std::vector<std::string>& sets) {
  try {
    (void)loadMission(hallway(), sets);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MissionEstimation, UkfAndItsOptionsLoad) {
  const Mission m = loadMission(hallway(), {"estimator=ukf", "estimation.window=8", "estimation.max_features=90",
                                            "estimation.feature_noise_px=0.7", "estimation.use_ransac=false"});
  EXPECT_EQ(m.estimator, core::EstimatorKind::kUkf);
  EXPECT_EQ(m.estimation.window, 8);
  EXPECT_EQ(m.estimation.front_end.max_features, 90);
  EXPECT_DOUBLE_EQ(m.estimation.updater.feature_noise_px, 0.7);
  EXPECT_FALSE(m.estimation.front_end.use_ransac);
  EXPECT_NE(m.describe().find("S-UKF-LG"), std::string::npos) << "the options are printed at start";
}

TEST(MissionEstimation, DefaultsWithoutAnEstimationBlock) {
  const Mission m = loadMission(hallway(), {"estimator=ukf"});
  const estimation::EstimatorOptions defaults;
  EXPECT_EQ(m.estimation.window, defaults.window);
  EXPECT_DOUBLE_EQ(m.estimation.initial_position_sigma, defaults.initial_position_sigma);
}

TEST(MissionEstimation, UkfGetsTheWholePeriodAndCpu1AsDefaultsUnlessTheMissionSetsThem) {
  const Mission ukf = loadMission(hallway(), {"estimator=ukf"});
  const Mission imu = loadMission(hallway(), {"estimator=imu"});
  EXPECT_DOUBLE_EQ(ukf.task("estimation").deadlineMs(), 10.0);
  EXPECT_DOUBLE_EQ(imu.task("estimation").deadlineMs(), 5.0);
  EXPECT_EQ(ukf.task("estimation").cpu, 1) << "away from the sim's render on CPU 0";
  EXPECT_EQ(imu.task("estimation").cpu, 1) << "away from the sim's render on CPU 0";
  EXPECT_EQ(imu.task("sim").cpu, 0);
  EXPECT_EQ(imu.task("control").cpu, 0);
  EXPECT_EQ(imu.task("mapping").cpu, 0) << "below the sim and control, off the CPU estimation and planning share";
  EXPECT_EQ(imu.task("planning").cpu, 1);
  const Mission set = loadMission(hallway(), {"estimator=ukf", "tasks.estimation.deadline_ms=4"});
  EXPECT_DOUBLE_EQ(set.task("estimation").deadlineMs(), 4.0);
}

TEST(MissionEstimation, PlannerClearanceGetsTheEstimationMargin) {
  const Mission truth = loadMission(hallway(), {});
  const Mission ukf = loadMission(hallway(), {"estimator=ukf"});
  EXPECT_DOUBLE_EQ(truth.estimation_margin_m, 0.0);
  EXPECT_DOUBLE_EQ(ukf.estimation_margin_m, 0.0) << "off by default";
  EXPECT_DOUBLE_EQ(ukf.nmpc.geometry.rrt.radius_m, truth.nmpc.geometry.rrt.radius_m);
  const Mission wide = loadMission(hallway(), {"estimator=ukf", "planner.estimation_margin_m=0.1"});
  EXPECT_NEAR(wide.nmpc.geometry.rrt.radius_m, truth.nmpc.geometry.rrt.radius_m + 0.1, 1e-12);
  EXPECT_NEAR(wide.nmpc.transcription.obstacle_radius_m, truth.nmpc.transcription.obstacle_radius_m + 0.1, 1e-12);
  EXPECT_NE(loadError({"planner.estimation_margin_m=-1"}).find("--set planner.estimation_margin_m: value -1 is out of range"),
            std::string::npos);
}

TEST(MissionEstimation, BadValuesNameTheKeyAndWhatIsAllowed) {
  struct Case {
    std::vector<std::string> sets;
    std::string expect;
  };
  const Case cases[] = {
      {{"estimator=kalman"}, "--set estimator: 'kalman' is not allowed (allowed: truth, imu, ukf)"},
      {{"estimation.windw=8"}, "--set estimation.windw: unknown key"},
      {{"estimation.window=1"}, "--set estimation.window: value 1 is out of range (allowed: 2 to 40)"},
      {{"estimation.feature_noise_px=abc"}, "--set estimation.feature_noise_px: 'abc' is not a number"},
      {{"estimation.chi2_confidence=1.5"}, "--set estimation.chi2_confidence: value 1.5 is out of range"},
      {{"estimation.use_ransac=maybe"}, "--set estimation.use_ransac: 'maybe' is not a boolean"},
      {{"estimation.klt_window_px=10"}, "klt_window_px must be odd"},
      {{"estimation.window=4", "estimation.min_track_length=6"}, "min_track_length (6) must not exceed window (4)"},
      {{"estimation=7"}, "estimation: expected a group of keys"},
  };
  for (const auto& c : cases) {
    const std::string err = loadError(c.sets);
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.sets.front() << " -> '" << err << "'";
  }
  // The block is validated for every estimator, so a typo never waits for the day it is used.
  EXPECT_NE(loadError({"estimator=truth", "estimation.windw=8"}).find("unknown key"), std::string::npos);
}

TEST(MissionEstimation, UnknownKeyInTheMissionFileNamesTheFile) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "mission_estimation";
  std::filesystem::create_directories(dir);
  const auto path = dir / "m.yaml";
  std::ofstream(path) << "name: m\nworld: " << (sourceDir() / "config/worlds/hallway.yaml").string()
                      << "\nairframe: " << (sourceDir() / "config/airframes/edge540.yaml").string()
                      << "\nstart: {position: [8, 9.6, 1.5]}\ngoal: {position: [47, 28.4, 1.5]}\n"
                      << "estimator: ukf\nestimation: {window: 10, max_featurs: 50}\n";
  try {
    (void)loadMission(path, {});
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: estimation.max_featurs: unknown key"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aerobat::apps
