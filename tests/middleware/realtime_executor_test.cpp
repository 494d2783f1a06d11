// RealtimeExecutor: deadline misses and overruns reported exactly for injected faults,
// healthy tasks unaffected, stop and finish behaviour, thread set-up reporting.
//
// Timing margins: healthy cycles do almost nothing and deadlines are 20 ms or more; injected
// faults exceed the deadline by 5 ms or more of pure sleep. The timing tests' tasks ask for
// SCHED_FIFO 10 so that compile jobs sharing the machine cannot delay their wake-ups by tens
// of ms. Even so, a stalled virtual CPU (host steal time) can push a healthy cycle past its
// deadline, so up to kLoadMargin extra misses/overruns per task are tolerated on healthy
// cycles; every injected fault must be reported, with its exact cycle index, and the
// statistics must agree exactly with the events.
#include "aerobat/middleware/realtime_executor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <pthread.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "aerobat/middleware/deadline_monitor.hpp"
#include "test_tasks.hpp"

namespace aerobat::middleware {
namespace {

using core::EventKind;
using core::kNsPerMs;
using test::CountingTask;

constexpr int kTestPriority = 10;
constexpr std::uint64_t kLoadMargin = 2;

RealtimeExecutorOptions quietOptions() {
  RealtimeExecutorOptions o;
  o.lock_memory = false;  // keep the test process's memory as it is
  o.cpu_dma_latency_us = -1;
  return o;
}

std::set<std::uint64_t> cyclesOf(const std::vector<core::Event>& events) {
  std::set<std::uint64_t> out;
  for (const auto& e : events) out.insert(e.cycle);
  return out;
}

TEST(RealtimeExecutor, ReportsExactlyTheInjectedDeadlineMisses) {
  RealtimeExecutor exec(quietOptions());
  CountingTask victim(TaskConfig::make("victim", 20.0, 25.0, kTestPriority));    // period 50 ms
  CountingTask control(TaskConfig::make("control", 25.0, 40.0, kTestPriority));  // period 40 ms
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(control);
  exec.add(monitor);
  constexpr std::uint64_t kEvery = 4;
  exec.injectOverrun("victim", kEvery, 30 * kNsPerMs);  // 5 ms past the deadline, within the period
  exec.run(2100 * kNsPerMs);                            // 42 releases: two healthy cycles after the last miss

  const TaskStats& vs = *exec.findStats("victim");
  const std::uint64_t cycles = vs.cycles();
  EXPECT_GE(cycles, 30U);  // 42 releases; margin for a loaded machine
  const auto events = test::drainEvents(monitor);
  const auto misses = test::eventsOf(events, EventKind::kDeadlineMiss, "victim");
  const std::set<std::uint64_t> missed = cyclesOf(misses);
  std::uint64_t injected = 0;
  for (std::uint64_t c = kEvery; c <= cycles; c += kEvery, ++injected) {
    EXPECT_EQ(missed.count(c), 1U) << "injected cycle " << c << " not reported";
  }
  EXPECT_EQ(misses.size(), missed.size());  // one event per missed cycle
  EXPECT_EQ(vs.deadlineMisses(), misses.size());
  EXPECT_GE(misses.size(), injected);
  EXPECT_LE(misses.size(), injected + kLoadMargin);
  for (const auto& e : misses) {
    EXPECT_EQ(e.deadline_ns, 25 * kNsPerMs);
    if (e.cycle % kEvery != 0) continue;
    EXPECT_GE(e.exec_ns, 30 * kNsPerMs);
    EXPECT_GE(e.value, 5.0);  // ms late
  }
  EXPECT_GE(vs.execTime().maxNs(), 30 * kNsPerMs);
  EXPECT_LE(exec.findStats("control")->deadlineMisses(), kLoadMargin);
  EXPECT_LE(test::eventsOf(events, EventKind::kDeadlineMiss, "control").size(), kLoadMargin);
  EXPECT_GE(exec.findStats("control")->cycles(), 40U);
  // Cycles continued after the misses.
  ASSERT_FALSE(misses.empty());
  EXPECT_GT(cycles, misses.back().cycle);
  EXPECT_EQ(victim.steps(), cycles);
  EXPECT_EQ(victim.commits(), cycles);
  EXPECT_EQ(victim.contractViolations(), 0);
  EXPECT_EQ(monitor.eventsDropped(), 0U);
  EXPECT_EQ(monitor.missRecordsDropped(), 0U);
}

TEST(RealtimeExecutor, AStallSleepsOnceInTheFirstReleaseAtOrAfterItsTime) {
  RealtimeExecutor exec(quietOptions());
  CountingTask victim(TaskConfig::make("victim", 50.0, 20.0, kTestPriority));  // period = deadline = 20 ms
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(monitor);
  exec.injectStall("victim", 390 * kNsPerMs, 70 * kNsPerMs);  // the release at 400 ms: 3.5 periods
  exec.run(1000 * kNsPerMs);

  const auto events = test::drainEvents(monitor);
  const auto misses = test::eventsOf(events, EventKind::kDeadlineMiss, "victim");
  // The stalled cycle (released at 400 ms) is reported; a loaded machine may add a few.
  const auto stalled =
      std::find_if(misses.begin(), misses.end(), [](const core::Event& e) { return e.t_ns == 400 * kNsPerMs; });
  ASSERT_NE(stalled, misses.end());
  EXPECT_GE(stalled->exec_ns, 70 * kNsPerMs);
  EXPECT_LE(misses.size(), 1 + kLoadMargin);
  // It ran past three releases (420, 440, 460 ms), which were skipped: once, not again.
  EXPECT_GE(exec.findStats("victim")->overruns(), 3U);
  EXPECT_LE(exec.findStats("victim")->overruns(), 3U + kLoadMargin);
  EXPECT_EQ(victim.contractViolations(), 0);
}

TEST(RealtimeExecutor, OverrunsSkipTheReleasesRunOver) {
  RealtimeExecutor exec(quietOptions());
  CountingTask victim(TaskConfig::make("victim", 50.0, 20.0, kTestPriority));  // period = deadline = 20 ms
  CountingTask control(TaskConfig::make("control", 50.0, 20.0, kTestPriority));
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(control);
  exec.add(monitor);
  constexpr std::uint64_t kEvery = 10;
  exec.injectOverrun("victim", kEvery, 50 * kNsPerMs);  // 2.5 periods
  exec.run(2000 * kNsPerMs);

  const TaskStats& vs = *exec.findStats("victim");
  const std::uint64_t occurrences = vs.cycles() / kEvery;
  EXPECT_GE(occurrences, 6U);  // 84 cycles in 2 s when on time
  const auto events = test::drainEvents(monitor);
  const auto overruns = test::eventsOf(events, EventKind::kOverrun, "victim");
  const std::set<std::uint64_t> overran = cyclesOf(overruns);
  for (std::uint64_t c = kEvery; c <= vs.cycles(); c += kEvery) {
    EXPECT_EQ(overran.count(c), 1U) << "injected cycle " << c << " has no overrun event";
  }
  EXPECT_GE(overruns.size(), occurrences);
  EXPECT_LE(overruns.size(), occurrences + kLoadMargin);
  std::uint64_t skipped_total = 0;
  std::string listing;
  for (const auto& e : overruns) {
    skipped_total += static_cast<std::uint64_t>(e.value);
    listing += " cycle " + std::to_string(e.cycle) + ": " + e.detailText().data() + ";";
    if (e.cycle % kEvery != 0) continue;
    // 2 skipped releases; 3 if the step started or ended more than 10 ms late.
    EXPECT_GE(e.value, 2.0) << "cycle " << e.cycle;
    EXPECT_LE(e.value, 3.0) << "cycle " << e.cycle;
  }
  EXPECT_EQ(vs.overruns(), skipped_total) << listing;  // statistics and events agree exactly
  EXPECT_GE(vs.deadlineMisses(), occurrences);
  EXPECT_LE(vs.deadlineMisses(), occurrences + kLoadMargin);
  EXPECT_LE(test::eventsOf(events, EventKind::kOverrun, "control").size(), kLoadMargin);
  EXPECT_LE(exec.findStats("control")->deadlineMisses(), kLoadMargin);
  EXPECT_EQ(victim.contractViolations(), 0);
}

TEST(RealtimeExecutor, RequestStopFromAnotherThreadEndsRunAndFinishesOnce) {
  RealtimeExecutor exec(quietOptions());
  CountingTask a(TaskConfig::make("a", 100.0, 10.0));
  CountingTask b(TaskConfig::make("b", 5.0, 200.0));
  std::vector<std::string> finish_order;
  a.logFinishTo(&finish_order);
  b.logFinishTo(&finish_order);
  exec.add(a);
  exec.add(b);
  std::thread stopper([&] {
    while (a.steps() < 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    exec.requestStop();
  });
  exec.run(Executor::kRunForever);
  stopper.join();
  EXPECT_TRUE(exec.stopRequested());
  EXPECT_GE(a.steps(), 10U);
  EXPECT_EQ(a.finishes(), 1);
  EXPECT_EQ(b.finishes(), 1);
  EXPECT_EQ(finish_order, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(a.steps(), a.commits());
}

TEST(RealtimeExecutor, RunsForTheDurationOnTheReleaseGrid) {
  RealtimeExecutor exec(quietOptions());
  CountingTask a(TaskConfig::make("a", 100.0, 10.0));
  exec.add(a);
  exec.run(300 * kNsPerMs);
  // Releases at 0, 10, ..., 290 ms: 30 unless an overrun skipped some (a late last cycle
  // may count skips past the end too).
  EXPECT_LE(a.steps(), 30U);
  EXPECT_GE(a.steps() + exec.stats(0).overruns(), 30U);
  EXPECT_EQ(a.contractViolations(), 0);
  EXPECT_GT(exec.epochNs(), 0);
  EXPECT_GE(exec.clock().now(), 300 * kNsPerMs - 10 * kNsPerMs);
}

/// Records its thread's name from inside step().
class NameProbe : public Task {
 public:
  using Task::Task;
  void step(core::TimeNs /*t*/) override {
    char buf[16] = {};
    pthread_getname_np(pthread_self(), buf, sizeof(buf));
    thread_name_ = buf;
  }
  std::string thread_name_;
};

TEST(RealtimeExecutor, NamesThreadsAndReportsSchedulingAttempts) {
  RealtimeExecutor exec;  // default options: tries mlockall too
  NameProbe probe(TaskConfig::make("estimation", 50.0, 20.0, /*priority=*/10, /*cpu=*/0));
  exec.add(probe);
  std::vector<std::string> report_at_start;
  exec.setStartedCallback([&](const Executor& e) { report_at_start = e.setupReport(); });
  exec.run(50 * kNsPerMs);
  EXPECT_EQ(probe.thread_name_, "ab-estimation");
  ASSERT_EQ(exec.threadSetup().size(), 1U);
  const ThreadSetupResult& r = exec.threadSetup()[0];
  EXPECT_TRUE(r.fifo_requested);
  EXPECT_TRUE(r.affinity_requested);
  EXPECT_TRUE(r.name_ok);
  // Whether SCHED_FIFO was granted depends on the machine; either way it is reported.
  EXPECT_NE(r.text.find("SCHED_FIFO 10"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find(r.fifo_ok ? "ok" : "refused"), std::string::npos) << r.text;
  ASSERT_EQ(report_at_start.size(), 3U);
  EXPECT_NE(report_at_start[0].find("mlockall"), std::string::npos);
  EXPECT_NE(report_at_start[1].find("cpu_dma_latency"), std::string::npos);
  EXPECT_EQ(report_at_start[2], r.text);
}

TEST(RealtimeExecutor, TaskExceptionStopsTheRunAndIsRethrown) {
  RealtimeExecutor exec(quietOptions());
  CountingTask bad(TaskConfig::make("bad", 100.0, 10.0));
  CountingTask good(TaskConfig::make("good", 100.0, 10.0));
  bad.throwAtStep(3);
  exec.add(bad);
  exec.add(good);
  EXPECT_THROW(exec.run(Executor::kRunForever), std::runtime_error);
  EXPECT_EQ(bad.steps(), 3U);
  EXPECT_EQ(bad.finishes(), 1);
  EXPECT_EQ(good.finishes(), 1);
}

TEST(RealtimeExecutor, RejectsMisuse) {
  RealtimeExecutor exec(quietOptions());
  CountingTask a(TaskConfig::make("a", 100.0, 10.0));
  CountingTask a2(TaskConfig::make("a", 50.0, 10.0));
  exec.add(a);
  EXPECT_THROW(exec.add(a2), core::ConfigError);
  EXPECT_THROW(exec.injectOverrun("nope", 2, kNsPerMs), core::ConfigError);
  EXPECT_THROW(exec.injectOverrun("a", 0, kNsPerMs), core::ConfigError);
  exec.run(10 * kNsPerMs);
  EXPECT_THROW(exec.run(10 * kNsPerMs), std::logic_error);
}

}  // namespace
}  // namespace aerobat::middleware
