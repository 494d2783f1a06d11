// The telemetry side of DDS: the state topics' deadline rule, and a flight whose DDS cannot
// start (an interface that does not exist) flies on, says so once and reports DDS off.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "aerobat/apps/dds_bridge.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"

namespace aerobat::apps {
namespace {

std::filesystem::path sourceDir() {
  const char* d = std::getenv("AEROBAT_SOURCE_DIR");
  return d ? std::filesystem::path(d) : std::filesystem::current_path();
}

TEST(DdsBridge, StateDeadlineIsTwoPeriodsOfTheWireRate) {
  // 100 Hz samples forwarded by a 20 Hz telemetry task reach the wire every 50 ms.
  EXPECT_EQ(DdsBridge::stateDeadlineNs(100.0, 20.0), 100 * core::kNsPerMs);
  // A telemetry task faster than the producer: the producer's period counts.
  EXPECT_EQ(DdsBridge::stateDeadlineNs(100.0, 200.0), 20 * core::kNsPerMs);
}

TEST(DdsBridge, FlightWithoutWorkingDdsFliesOnAndSaysSoOnce) {
  Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml",
                          {"time_limit_s=1", "dds.interface=no-such-if0", "dds.domain=231"});
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_FALSE(s.dds_active);
  EXPECT_NEAR(s.flight_time_s, 1.0, 1e-9);  // the flight ran to its time limit
  int unavailable = 0;
  for (const auto& e : log.events) unavailable += e.kind == core::EventKind::kDdsUnavailable;
  EXPECT_EQ(unavailable, 1);
}

TEST(DdsBridge, NoDdsFlagLeavesDdsOff) {
  Mission m = loadMission(sourceDir() / "config/missions/hallway.yaml", {"time_limit_s=0.5"});
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  args.no_dds = true;
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_FALSE(s.dds_active);
  for (const auto& e : log.events) EXPECT_NE(e.kind, core::EventKind::kDdsUnavailable);
}

}  // namespace
}  // namespace aerobat::apps
