// TaskConfig: loading `tasks.<name>` from YAML and validation messages.
#include "aerobat/middleware/task_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "aerobat/core/config.hpp"

namespace aerobat::middleware {
namespace {

TaskConfig planningDefaults() {
  return TaskConfig::make("planning", 5.0, 200.0, 0, -1);
}

core::ConfigNode tasksNode(const std::string& yaml) {
  return core::ConfigNode::parse(yaml, "mission.yaml").child("tasks");
}

std::string errorOf(const std::string& yaml) {
  try {
    static_cast<void>(TaskConfig::fromConfig(tasksNode(yaml), "planning", planningDefaults()));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskConfig, MakeComputesPeriodAndDeadline) {
  const TaskConfig c = TaskConfig::make("control", 100.0, 5.0, 80, 1 % onlineCpuCount());
  EXPECT_EQ(c.period_ns, 10 * core::kNsPerMs);
  EXPECT_EQ(c.deadline_ns, 5 * core::kNsPerMs);
  EXPECT_EQ(c.priority, 80);
  EXPECT_DOUBLE_EQ(c.rateHz(), 100.0);
  EXPECT_NE(c.describe().find("control"), std::string::npos);
}

TEST(TaskConfig, DefaultsWhenTheMissionSaysNothing) {
  const TaskConfig c = TaskConfig::fromConfig(tasksNode("tasks: {}\n"), "planning", planningDefaults());
  EXPECT_EQ(c.name, "planning");
  EXPECT_EQ(c.period_ns, 200 * core::kNsPerMs);
  EXPECT_EQ(c.deadline_ns, 200 * core::kNsPerMs);
  EXPECT_EQ(c.priority, 0);
  EXPECT_EQ(c.cpu, -1);
}

TEST(TaskConfig, ReadsAllKeys) {
  const TaskConfig c = TaskConfig::fromConfig(
      tasksNode("tasks:\n  planning: {rate_hz: 20, deadline_ms: 40, priority: 50, cpu: 0}\n"), "planning",
      planningDefaults());
  EXPECT_EQ(c.period_ns, 50 * core::kNsPerMs);
  EXPECT_EQ(c.deadline_ns, 40 * core::kNsPerMs);
  EXPECT_EQ(c.priority, 50);
  EXPECT_EQ(c.cpu, 0);
}

TEST(TaskConfig, FasterRateShrinksTheDefaultDeadlineToThePeriod) {
  const TaskConfig c = TaskConfig::fromConfig(tasksNode("tasks:\n  planning: {rate_hz: 20}\n"), "planning",
                                              planningDefaults());
  EXPECT_EQ(c.deadline_ns, c.period_ns);
}

TEST(TaskConfig, RejectsBadValuesNamingFileAndKey) {
  std::string e = errorOf("tasks:\n  planning: {rate_hz: 0}\n");
  EXPECT_NE(e.find("mission.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("tasks.planning.rate_hz"), std::string::npos) << e;
  e = errorOf("tasks:\n  planning: {rate_hz: 10, deadline_ms: 150}\n");
  EXPECT_NE(e.find("tasks.planning.deadline_ms"), std::string::npos) << e;
  e = errorOf("tasks:\n  planning: {deadline_ms: 0}\n");
  EXPECT_NE(e.find("tasks.planning.deadline_ms"), std::string::npos) << e;
  e = errorOf("tasks:\n  planning: {priority: 100}\n");
  EXPECT_NE(e.find("tasks.planning.priority"), std::string::npos) << e;
  e = errorOf("tasks:\n  planning: {cpu: 4096}\n");
  EXPECT_NE(e.find("tasks.planning.cpu"), std::string::npos) << e;
  e = errorOf("tasks:\n  planning: {cpu: -2}\n");
  EXPECT_NE(e.find("tasks.planning.cpu"), std::string::npos) << e;
  e = errorOf("tasks:\n  planning: {rate_hz: fast}\n");
  EXPECT_NE(e.find("tasks.planning.rate_hz"), std::string::npos) << e;
}

TEST(TaskConfig, UnknownKeysAreLeftForRejectUnknownKeys) {
  const core::ConfigNode root =
      core::ConfigNode::parse("tasks:\n  planning: {rate_hz: 5, rate: 3}\n", "mission.yaml");
  static_cast<void>(TaskConfig::fromConfig(root.child("tasks"), "planning", planningDefaults()));
  EXPECT_THROW(root.rejectUnknownKeys(), core::ConfigError);
}

TEST(TaskConfig, ValidateRejectsProgrammaticMistakes) {
  TaskConfig c = TaskConfig::make("control", 100.0, 10.0);
  c.deadline_ns = c.period_ns + 1;
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = TaskConfig::make("control", 100.0, 10.0);
  c.name = "a-name-longer-than-fifteen";
  EXPECT_THROW(c.validate(), core::ConfigError);
  EXPECT_THROW(static_cast<void>(TaskConfig::make("control", -1.0, 10.0)), core::ConfigError);
  EXPECT_THROW(static_cast<void>(TaskConfig::make("control", 100.0, 0.0)), core::ConfigError);
}

}  // namespace
}  // namespace aerobat::middleware
