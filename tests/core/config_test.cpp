#include "aerobat/core/config.hpp"

#include <fstream>

#include <gtest/gtest.h>

namespace aerobat::core {
namespace {

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, ReadsValuesAndDefaults) {
  auto c = ConfigNode::parse("a: 2.5\nb: {c: 3, name: time}\nlist: [1, 2, 3]\n", "m.yaml");
  EXPECT_DOUBLE_EQ(c.getNumber("a", 0.0, 0.0, 10.0), 2.5);
  EXPECT_DOUBLE_EQ(c.getNumber("missing", 7.0, 0.0, 10.0), 7.0);
  const auto b = c.child("b");
  EXPECT_EQ(b.getInt("c", 0, 0, 5), 3);
  EXPECT_EQ(b.getEnum("name", "x", {"time", "frontier_midpoint"}), "time");
  EXPECT_EQ(c.getVec3("list", Eigen::Vector3d::Zero()), Eigen::Vector3d(1, 2, 3));
  EXPECT_NO_THROW(c.rejectUnknownKeys());
}

TEST(ConfigNode, MissingRequiredKeyNamesFileAndKey) {
  auto c = ConfigNode::parse("planner: {}\n", "missions/m.yaml");
  EXPECT_EQ(errorOf([&] { (void)c.child("planner").require<double>("rate_hz"); }),
            "missions/m.yaml: planner.rate_hz: missing required key");
}

TEST(ConfigNode, WrongTypeNamesValueAndExpectedType) {
  auto c = ConfigNode::parse("planner: {rate_hz: fast}\n", "m.yaml");
  EXPECT_EQ(errorOf([&] { (void)c.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0); }),
            "m.yaml: planner.rate_hz: 'fast' is not a number");
}

TEST(ConfigNode, OutOfRangeAndBadEnumSayWhatIsAllowed) {
  auto c = ConfigNode::parse("rate_hz: -1\nhorizon: frontr\n", "m.yaml");
  EXPECT_EQ(errorOf([&] { (void)c.getNumber("rate_hz", 5.0, 0.1, 100.0); }),
            "m.yaml: rate_hz: value -1 is out of range (allowed: 0.1 to 100)");
  EXPECT_EQ(errorOf([&] { (void)c.getEnum("horizon", "time", {"time", "frontier_midpoint"}); }),
            "m.yaml: horizon: 'frontr' is not allowed (allowed: time, frontier_midpoint)");
}

TEST(ConfigNode, UnknownKeyIsRejectedWithSiblings) {
  auto c = ConfigNode::parse("planner: {rate_hz: 5, rat_hz: 6}\n", "m.yaml");
  (void)c.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0);
  EXPECT_EQ(errorOf([&] { c.rejectUnknownKeys(); }), "m.yaml: planner.rat_hz: unknown key (allowed here: rate_hz)");
}

TEST(ConfigNode, OverrideSetsNestedValuesParsedAsYaml) {
  auto c = ConfigNode::parse("goal: {position: [1, 2, 3]}\nsensor: lidar\n", "m.yaml");
  c.applyOverride("goal.position=[30,12,1.5]");
  c.applyOverride("sensor=stereo");
  c.applyOverride("planner.rate_hz=20");
  EXPECT_EQ(c.child("goal").getVec3("position", Eigen::Vector3d::Zero()), Eigen::Vector3d(30, 12, 1.5));
  EXPECT_EQ(c.getEnum("sensor", "lidar", {"lidar", "stereo"}), "stereo");
  EXPECT_DOUBLE_EQ(c.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0), 20.0);
  EXPECT_NO_THROW(c.rejectUnknownKeys());
}

TEST(ConfigNode, UnknownOverrideKeyIsRejectedAsSet) {
  auto c = ConfigNode::parse("planner: {rate_hz: 5}\n", "m.yaml");
  c.applyOverride("planner.horizn=time");
  (void)c.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0);
  EXPECT_EQ(errorOf([&] { c.rejectUnknownKeys(); }), "--set planner.horizn: unknown key (allowed here: rate_hz)");
}

TEST(ConfigNode, BadOverrideValueIsReportedAsSet) {
  auto c = ConfigNode::parse("planner: {rate_hz: 5}\n", "m.yaml");
  c.applyOverride("planner.rate_hz=abc");
  EXPECT_EQ(errorOf([&] { (void)c.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0); }),
            "--set planner.rate_hz: 'abc' is not a number");
  EXPECT_EQ(errorOf([&] { c.applyOverride("noequals"); }),
            "--set 'noequals': expected key=value (e.g. planner.rate_hz=10)");
  EXPECT_EQ(errorOf([&] { c.applyOverride("planner.rate_hz.x=1"); }),
            "--set planner.rate_hz.x: 'planner.rate_hz' is a value, not a group of keys");
}

TEST(ConfigNode, AnEmptyOverrideValueIsRefusedNamingTheKey) {
  auto c = ConfigNode::parse("sensor: stereo\n", "m.yaml");
  EXPECT_EQ(errorOf([&] { c.applyOverride("sensor="); }),
            "--set 'sensor=': empty value for sensor (expected key=value with a non-empty value)");
  EXPECT_EQ(c.getEnum("sensor", "lidar", {"lidar", "stereo"}), "stereo") << "the refused override changed nothing";
}

TEST(ConfigNode, AnUnknownDottedOverrideNamesTheWholeKeyAndSet) {
  auto c = ConfigNode::parse("planner: {rate_hz: 5}\n", "m.yaml");
  c.applyOverride("no.such.key=1");
  (void)c.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0);
  EXPECT_EQ(errorOf([&] { c.rejectUnknownKeys(); }), "--set no.such.key: unknown key 'no' (allowed here: planner)");
  auto d = ConfigNode::parse("planner: {rate_hz: 5}\n", "m.yaml");
  d.applyOverride("planner.sub.key=1");
  (void)d.child("planner").getNumber("rate_hz", 5.0, 0.1, 100.0);
  EXPECT_EQ(errorOf([&] { d.rejectUnknownKeys(); }),
            "--set planner.sub.key: unknown key 'planner.sub' (allowed here: rate_hz)");
}

// Found by the mission fuzz target (tests/fuzz/regressions/mission/sequence_as_key.yaml): a
// list used as a key — `{position, [4, 2.6, 1.5]}` is a map whose second key is a list — threw
// yaml-cpp's bad conversion out of rejectUnknownKeys (exit 1, no file, no key).
TEST(ConfigNode, AListOrAMapUsedAsAKeyIsAConfigErrorNamingFileAndLine) {
  auto c = ConfigNode::parse("name: x\nstart: {position, [4, 2.6, 1.5], yaw: 0}\n", "m.yaml");
  (void)c.get<std::string>("name", "");
  (void)c.child("start").getVec3("position", Eigen::Vector3d::Zero());  // `position` is null: the default
  EXPECT_EQ(errorOf([&] { c.rejectUnknownKeys(); }), "m.yaml:2: start: a list is used as a key (a key must be a name)");
  auto top = ConfigNode::parse("? {a: 1}\n: 2\n", "w.yaml");
  EXPECT_EQ(errorOf([&] { top.rejectUnknownKeys(); }), "w.yaml:1: a map is used as a key (a key must be a name)");
  for (const auto& kv : top.yaml()) {
    EXPECT_EQ(errorOf([&] { (void)top.keyName(kv.first); }), "w.yaml:1: a map is used as a key (a key must be a name)");
  }
}

TEST(ConfigNode, FileErrors) {
  EXPECT_EQ(errorOf([] { (void)ConfigNode::loadFile("/nonexistent/m.yaml"); }), "/nonexistent/m.yaml: file not found");
  const std::string path = ::testing::TempDir() + "/bad.yaml";
  std::ofstream(path) << "a: [1, 2\nb: 3\n";
  const std::string msg = errorOf([&] { (void)ConfigNode::loadFile(path); });
  EXPECT_NE(msg.find(path + ":"), std::string::npos);
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos);
}

TEST(ConfigNode, PathsResolveRelativeToTheirFile) {
  const std::string dir = ::testing::TempDir() + "/cfgdir";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/m.yaml") << "world: ../worlds/hallway.yaml\n";
  auto c = ConfigNode::loadFile(dir + "/m.yaml");
  EXPECT_EQ(c.getPath("world", ""),
            (std::filesystem::absolute(dir) / "../worlds/hallway.yaml").lexically_normal());
  c.applyOverride("world=rel/w.yaml");
  EXPECT_EQ(c.getPath("world", ""), std::filesystem::absolute("rel/w.yaml"));
}

}  // namespace
}  // namespace aerobat::core
