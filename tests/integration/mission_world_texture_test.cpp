// A mission's `world_texture:` override of its world's wall_texture (issue #17: the feature
// scarcity sweep, `--vary world_texture.patch_fraction=…`): the keys it sets win, the others
// keep the world's values, bad values and unknown keys are refused naming `--set`.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace aerobat::apps
