// The wiring table (apps/src/stack.cpp) and `aerobat run --print-wiring`: every channel has one
// producer and one consumer, the data flows follow the mission's modes, the record refuses a
// second producer or consumer, and the command prints the graph without flying.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/dds_bridge.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/stack.hpp"
#include "aerobat/middleware/make_executor.hpp"
#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;

/// The wiring of `mission` with `sets` applied, built but never run.
Wiring wiringOf(const std::string& mission, const std::vector<std::string>& sets) {
  const Mission m = loadMission(sourceDir() / "config/missions" / mission, sets);
  auto executor = middleware::makeExecutor("lockstep");
  const auto stack = buildStack(m, StackEnv{.executor = *executor, .request_stop = [] {}, .dds = nullptr});
  return stack->wiring;
}

std::set<std::string> channelNames(const Wiring& w) {
  std::set<std::string> out;
  for (const auto& c : w.channels()) out.insert(c.name);
  return out;
}

TEST(Wiring, EveryChannelOfTheDefaultMissionHasOneProducerAndOneConsumer) {
  const Wiring w = wiringOf("default.yaml", {});
  ASSERT_EQ(w.tasks().size(), kTaskNames.size());
  for (std::size_t i = 0; i < kTaskNames.size(); ++i) EXPECT_EQ(w.tasks()[i].config.name, kTaskNames[i]);
  std::map<std::string, int> produced, consumed;
  for (const auto& c : w.channels()) {
    EXPECT_FALSE(c.producer.empty()) << c.name;
    ASSERT_EQ(c.consumers.size(), 1U) << c.name;
    ++produced[c.producer];
    ++consumed[c.consumers.front()];
  }
  // Stereo, S-UKF-LG, observed map: frames go to estimation and mapping, no LIDAR scans.
  const auto names = channelNames(w);
  EXPECT_TRUE(names.count("frames_to_estimation"));
  EXPECT_TRUE(names.count("frames_to_mapping"));
  EXPECT_FALSE(names.count("lidar"));
  EXPECT_EQ(consumed["telemetry"], 10) << "4 logs, the map, 5 event queues";
  EXPECT_EQ(produced["sim"], 6);
  // Each task's in/out lists are exactly the channels it consumes and produces.
  for (const auto& t : w.tasks()) {
    EXPECT_EQ(static_cast<int>(t.out.size()), produced[t.config.name]) << t.config.name;
    EXPECT_EQ(static_cast<int>(t.in.size()), consumed[t.config.name]) << t.config.name;
  }
}

/// The wiring with DDS running (a DdsBridge on a domain of its own, on `lo`).
Wiring wiringWithDds(const std::string& mission, std::vector<std::string> sets) {
  sets.push_back("dds.domain=228");
  const Mission m = loadMission(sourceDir() / "config/missions" / mission, sets);
  auto executor = middleware::makeExecutor("lockstep");
  const auto stack =
      buildStack(m, StackEnv{.executor = *executor, .request_stop = [] {}, .dds = std::make_unique<DdsBridge>(m)});
  return stack->wiring;
}

TEST(Wiring, TheCameraReachesTelemetryOnlyWithDdsTheCameraKeyAndRenderedFrames) {
  const Wiring on = wiringWithDds("default.yaml", {"dds.camera=true"});
  const auto it = std::find_if(on.channels().begin(), on.channels().end(),
                               [](const auto& c) { return c.name == "camera_to_telemetry"; });
  ASSERT_NE(it, on.channels().end());
  EXPECT_EQ(it->producer, "sim");
  EXPECT_EQ(it->consumers, std::vector<std::string>{"telemetry"});
  EXPECT_EQ(it->kind, "mailbox");
  EXPECT_FALSE(channelNames(wiringWithDds("default.yaml", {})).count("camera_to_telemetry")) << "dds.camera off";
  EXPECT_FALSE(channelNames(wiringOf("default.yaml", {"dds.camera=true"})).count("camera_to_telemetry"))
      << "DDS off";
  // A LIDAR flight on the truth renders no frames: the key asks for none.
  EXPECT_FALSE(channelNames(wiringWithDds("hallway.yaml", {"dds.camera=true"})).count("camera_to_telemetry"));
}

TEST(Wiring, ModesDecideTheSensorFlows) {
  const auto known = channelNames(wiringOf("hallway.yaml", {}));
  EXPECT_FALSE(known.count("lidar"));
  EXPECT_FALSE(known.count("frames_to_estimation"));
  EXPECT_FALSE(known.count("frames_to_mapping"));
  const auto lidar = channelNames(wiringOf("hallway.yaml", {"map=observed", "estimator=ukf"}));
  EXPECT_TRUE(lidar.count("lidar"));
  EXPECT_TRUE(lidar.count("frames_to_estimation"));
  EXPECT_FALSE(lidar.count("frames_to_mapping"));
}

TEST(Wiring, TheVisibilityCostGetsItsFeaturesFromTheFrontEndOrTheLandmarkCamera) {
  EXPECT_FALSE(channelNames(wiringOf("hallway.yaml", {"estimator=ukf"})).count("features_to_planning"));
  const auto ukf = channelNames(wiringOf("hallway.yaml", {"estimator=ukf", "planner.visibility_cost=1"}));
  EXPECT_TRUE(ukf.count("features_to_planning"));
  EXPECT_FALSE(ukf.count("landmarks")) << "S-UKF-LG's own front end gives the features";
  const auto truth = channelNames(wiringOf("hallway.yaml", {"planner.visibility.enabled=true"}));
  EXPECT_TRUE(truth.count("features_to_planning"));
  EXPECT_TRUE(truth.count("landmarks")) << "without S-UKF-LG, the landmark camera";
}

TEST(Wiring, RefusesASecondProducerOrConsumer) {
  QueueChannel<int, 4> q{{"q", "int"}};
  Wiring w;
  w.task(middleware::TaskConfig::make("a", 10.0, 10.0));
  w.task(middleware::TaskConfig::make("b", 10.0, 10.0));
  auto writer = w.writer(q, "a");
  auto reader = w.reader(q, "b");
  EXPECT_THROW((void)w.writer(q, "b"), std::logic_error);
  EXPECT_THROW((void)w.reader(q, "a"), std::logic_error);
  EXPECT_THROW(w.task(middleware::TaskConfig::make("a", 10.0, 10.0)), std::logic_error);
  ASSERT_TRUE(writer.tryPush(7));
  ASSERT_NE(reader.front(), nullptr);
  EXPECT_EQ(*reader.front(), 7);
  EXPECT_EQ(w.text(), "task a rate_hz=10 deadline_ms=10 priority=0 cpu=-1 in=[] out=[q]\n"
                      "task b rate_hz=10 deadline_ms=10 priority=0 cpu=-1 in=[q] out=[]\n"
                      "channel q int queue[4] a -> b\n");
}

TEST(Wiring, UnconnectedEndpointsReadNothing) {
  middleware::QueueReader<int, 4> r;
  EXPECT_FALSE(r.connected());
  EXPECT_EQ(r.front(), nullptr);
  r.drain();
  EXPECT_EQ(r.rejectedPushes(), 0U);
}

TEST(Cli, PrintWiringFlag) {
  EXPECT_EQ(parseRunArgs({"--print-wiring"}).print_wiring, RunArgs::PrintWiring::kText);
  EXPECT_EQ(parseRunArgs({"--print-wiring=mermaid"}).print_wiring, RunArgs::PrintWiring::kMermaid);
  EXPECT_EQ(parseRunArgs({}).print_wiring, RunArgs::PrintWiring::kNone);
  EXPECT_THROW((void)parseRunArgs({"--print-wiring=dot"}), core::ConfigError);
}

#ifdef AEROBAT_EXE
TEST(RunCommand, PrintWiringPrintsTheGraphAndFliesNothing) {
  const test::ProcResult r = test::runExe("run " + (sourceDir() / "config/missions/default.yaml").string() +
                                          " --print-wiring");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  int tasks = 0, channels = 0;
  for (std::string line; std::getline(lines, line);) {
    tasks += line.rfind("task ", 0) == 0;
    channels += line.rfind("channel ", 0) == 0;
    EXPECT_EQ(line.find("flying"), std::string::npos) << "it must not fly";
  }
  EXPECT_EQ(tasks, 7);
  EXPECT_EQ(channels, 20);
  EXPECT_NE(r.out.find("task planning rate_hz=5 deadline_ms=200 priority=40 cpu=1 in=[map_to_planning,"
                       "estimate_to_planning] out=[policy,plan_log,planning_events]"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("channel imu ImuSample queue[512] sim -> estimation"), std::string::npos) << r.out;
  const test::ProcResult m = test::runExe("run " + (sourceDir() / "config/missions/hallway.yaml").string() +
                                          " --print-wiring=mermaid --set tasks.planning.rate_hz=20");
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(m.out.rfind("flowchart LR\n", 0), 0U) << m.out;
  EXPECT_NE(m.out.find("planning[\"planning<br/>20 Hz, 50 ms\"]"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("control -.->|\"command: CommandMsg\"| sim"), std::string::npos) << m.out;
}
#endif

}  // namespace
}  // namespace aerobat::apps
