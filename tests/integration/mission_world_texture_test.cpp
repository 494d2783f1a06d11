// A mission's `world_texture:` override of its world's wall_texture (issue #17: the feature
// scarcity sweep, `--vary world_texture.patch_fraction=…`): the keys it sets win, the others
// keep the world's values, bad values and unknown keys are refused naming `--set`. And the
// visibility cost's mission keys (planner.visibility, planner.visibility_cost).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aerobat/apps/mission.hpp"
#include "aerobat/core/config.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;

Mission load(const std::string& mission, const std::vector<std::string>& sets) {
  return loadMission(sourceDir() / "config/missions" / mission, sets);
}

std::string loadError(const std::string& mission, const std::vector<std::string>& sets) {
  try {
    (void)load(mission, sets);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MissionWorldTexture, WithoutTheKeyTheWorldKeepsItsOwnTexture) {
  EXPECT_TRUE(load("hallway.yaml", {}).world->wallTexture().full());
  EXPECT_DOUBLE_EQ(load("hallway_feature_poor.yaml", {}).world->wallTexture().patch_fraction, 0.1);
}

TEST(MissionWorldTexture, TheOverrideWinsAndTheRestKeepsTheWorldsValues) {
  const Mission m = load("hallway.yaml", {"world_texture.patch_fraction=0.3", "world_texture.seed=7"});
  EXPECT_DOUBLE_EQ(m.world->wallTexture().patch_fraction, 0.3);
  EXPECT_EQ(m.world->wallTexture().seed, 7U);
  EXPECT_DOUBLE_EQ(m.world->wallTexture().patch_size_m, sim::WallTextureOptions{}.patch_size_m);
  // The §5.4 world's explicit patches stay when only the random fraction changes.
  const Mission base = load("straight_one_patch.yaml", {});
  const Mission more = load("straight_one_patch.yaml", {"world_texture.patch_fraction=0.2"});
  ASSERT_FALSE(base.world->wallTexture().patches.empty());
  EXPECT_EQ(more.world->wallTexture().patches.size(), base.world->wallTexture().patches.size());
  EXPECT_DOUBLE_EQ(more.world->wallTexture().patch_fraction, 0.2);
  // Back to the full texture.
  EXPECT_TRUE(load("hallway_feature_poor.yaml", {"world_texture.patch_fraction=1"}).world->wallTexture().full());
}

TEST(MissionWorldTexture, BadValuesAndUnknownKeysAreRefusedNamingSet) {
  const std::string bad = loadError("hallway.yaml", {"world_texture.patch_fraction=1.5"});
  EXPECT_NE(bad.find("--set world_texture.patch_fraction"), std::string::npos) << bad;
  const std::string unknown = loadError("hallway.yaml", {"world_texture.patchfraction=0.5"});
  EXPECT_NE(unknown.find("world_texture.patchfraction"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown key"), std::string::npos) << unknown;
}

TEST(MissionVisibility, TheCostsKeysReachTheTranscription) {
  EXPECT_FALSE(load("hallway.yaml", {}).nmpc.transcription.visibility.enabled);
  const Mission m = load("hallway.yaml", {"estimator=ukf", "planner.visibility_cost=2"});
  EXPECT_TRUE(m.nmpc.transcription.visibility.enabled);
  EXPECT_EQ(m.nmpc.transcription.visibility.weight, 2.0);
  const Mission g = load("hallway.yaml", {"estimator=ukf", "planner.visibility.enabled=true",
                                          "planner.visibility.max_iterations=5"});
  EXPECT_EQ(g.nmpc.transcription.visibility.max_iterations, 5);
  EXPECT_NE(g.describe().find("visibility cost (thesis eq. 5.1-5.2): on"), std::string::npos);
}

TEST(MissionVisibility, TheCostWithoutAFrontEndNeedsLandmarks) {
  EXPECT_EQ(loadError("hallway.yaml", {"planner.visibility_cost=1"}), "") << "hallway has landmarks";
  // The hallway's map without its landmarks.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "aerobat_no_landmarks";
  std::filesystem::create_directories(dir);
  const std::filesystem::path cfg = sourceDir() / "config";
  std::ofstream(dir / "world.yaml") << "image: " << (cfg / "worlds/hallway.pgm").string()
                                    << "\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\nwall_height: 3.0\n";
  std::ofstream(dir / "mission.yaml") << "world: world.yaml\nairframe: " << (cfg / "airframes/edge540.yaml").string()
                                      << "\nstart: {position: [8, 9.6, 1.5], yaw: 0, speed: 6.0}\n"
                                         "goal: {position: [47, 28.4, 1.5], tolerance_m: 0.5}\n";
  const auto error = [&](const std::vector<std::string>& sets) {
    try {
      (void)loadMission(dir / "mission.yaml", sets);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({}), "");
  const std::string e = error({"planner.visibility_cost=1"});
  EXPECT_NE(e.find("planner.visibility_cost"), std::string::npos) << e;
  EXPECT_NE(e.find("has none"), std::string::npos) << e;
  EXPECT_EQ(error({"planner.visibility_cost=1", "estimator=ukf"}), "") << "S-UKF-LG's front end needs no landmarks";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aerobat::apps
