// DeadlineMonitor: event contents, queue-full accounting, the summary.json `tasks` block.
#include "aerobat/middleware/deadline_monitor.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "aerobat/middleware/lockstep_executor.hpp"
#include "test_tasks.hpp"

namespace aerobat::middleware {
namespace {

using core::EventKind;
using core::kNsPerMs;
using test::CountingTask;

TEST(DeadlineMonitor, MissRecordBecomesAnEvent) {
  MissRecord r;
  r.kind = MissRecord::Kind::kDeadlineMiss;
  r.cycle = 12;
  r.t_release_ns = 550 * kNsPerMs;
  r.exec_ns = 14 * kNsPerMs;
  r.response_ns = 15 * kNsPerMs;
  r.deadline_ns = 10 * kNsPerMs;
  const core::Event e = DeadlineMonitor::toEvent("planning", r);
  EXPECT_EQ(e.kind, EventKind::kDeadlineMiss);
  EXPECT_EQ(e.taskName(), "planning");
  EXPECT_EQ(e.cycle, 12U);
  EXPECT_EQ(e.t_ns, 550 * kNsPerMs);
  EXPECT_EQ(e.exec_ns, 14 * kNsPerMs);
  EXPECT_EQ(e.deadline_ns, 10 * kNsPerMs);
  EXPECT_DOUBLE_EQ(e.value, 5.0);
  EXPECT_NE(e.detailText().find("late 5.000 ms"), std::string::npos) << e.detailText();

  r.kind = MissRecord::Kind::kOverrun;
  r.skipped = 3;
  const core::Event o = DeadlineMonitor::toEvent("planning", r);
  EXPECT_EQ(o.kind, EventKind::kOverrun);
  EXPECT_DOUBLE_EQ(o.value, 3.0);
  EXPECT_NE(o.detailText().find("skipped 3"), std::string::npos) << o.detailText();
}

TEST(DeadlineMonitor, FullMissQueueIsCountedAndReported) {
  LockstepExecutor exec;
  // Misses every cycle at 1 kHz; the monitor runs once (at t = 0) in a 1 s run, so the
  // records pile up in the 256-entry queue until finish() drains it.
  CountingTask flood(TaskConfig::make("flood", 1000.0, 0.5));
  DeadlineMonitor monitor(exec, TaskConfig::make("monitor", 1.0, 1000.0));
  exec.add(flood);
  exec.add(monitor);
  exec.injectOverrun("flood", 1, 600'000);  // 0.6 ms > 0.5 ms deadline, < 1 ms period
  exec.run(1000 * kNsPerMs);

  EXPECT_EQ(exec.findStats("flood")->deadlineMisses(), 1000U);
  constexpr std::uint64_t kLost = 1000 - Executor::kMissQueueCapacity;
  EXPECT_EQ(monitor.missRecordsDropped(), kLost);
  const auto events = test::drainEvents(monitor);
  const auto full = test::eventsOf(events, EventKind::kQueueFull, "flood");
  ASSERT_EQ(full.size(), 1U);
  EXPECT_DOUBLE_EQ(full[0].value, static_cast<double>(kLost));
  const auto misses = test::eventsOf(events, EventKind::kDeadlineMiss, "flood");
  ASSERT_EQ(misses.size(), Executor::kMissQueueCapacity);
  EXPECT_EQ(misses.front().cycle, 1U);  // the oldest records were kept
  EXPECT_EQ(misses.back().cycle, Executor::kMissQueueCapacity);
  EXPECT_EQ(monitor.eventsDropped(), 0U);
}

TEST(DeadlineMonitor, FullEventQueueIsCountedNotBlocking) {
  LockstepExecutor exec;
  CountingTask flood(TaskConfig::make("flood", 1000.0, 0.5));
  DeadlineMonitor monitor(exec, TaskConfig::make("monitor", 100.0, 10.0));
  exec.add(flood);
  exec.add(monitor);
  exec.injectOverrun("flood", 1, 600'000);
  exec.run(2000 * kNsPerMs);  // 2000 misses, nobody consumes events()
  EXPECT_EQ(monitor.missRecordsDropped(), 0U);
  EXPECT_EQ(monitor.eventsDropped(), 2000U - DeadlineMonitor::kEventCapacity);
  EXPECT_EQ(test::drainEvents(monitor).size(), DeadlineMonitor::kEventCapacity);
}

TEST(DeadlineMonitor, TasksJsonHasEveryTaskAndField) {
  LockstepExecutor exec;
  CountingTask control(TaskConfig::make("control", 100.0, 10.0));
  DeadlineMonitor monitor(exec);
  exec.add(control);
  exec.add(monitor);
  exec.run(1000 * kNsPerMs);
  const std::string json = monitor.tasksJson();
  const auto j = nlohmann::ordered_json::parse(json);
  ASSERT_TRUE(j.contains("control")) << json;
  const auto& c = j.at("control");
  std::vector<std::string> keys;
  for (const auto& [k, v] : c.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"rate_hz", "deadline_ms", "cycles", "deadline_misses", "overruns",
                                            "exec_p50_us", "exec_p99_us", "exec_max_us", "jitter_p99_us",
                                            "jitter_max_us"}))
      << json;
  EXPECT_EQ(c.at("rate_hz").get<double>(), 100.0);
  EXPECT_EQ(c.at("deadline_ms").get<double>(), 10.0);
  EXPECT_EQ(c.at("cycles").get<long>(), 100);
  EXPECT_EQ(c.at("deadline_misses").get<long>(), 0);
  EXPECT_EQ(c.at("overruns").get<long>(), 0);
  ASSERT_TRUE(j.contains("monitor")) << json;
  EXPECT_EQ(j.at("monitor").at("rate_hz").get<double>(), 10.0);
  EXPECT_EQ(j.at("monitor").at("deadline_ms").get<double>(), 100.0);
  EXPECT_EQ(j.at("monitor").at("cycles").get<long>(), 10);
}

}  // namespace
}  // namespace aerobat::middleware
