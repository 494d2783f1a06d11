// LockstepExecutor: exact, deterministic misses and overruns; output visibility at
// release + deadline (or at release for sensor tasks); stop and finish behaviour.
#include "aerobat/middleware/lockstep_executor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "aerobat/core/config.hpp"
#include "aerobat/core/random.hpp"
#include "aerobat/middleware/deadline_monitor.hpp"
#include "aerobat/middleware/mailbox.hpp"
#include "aerobat/middleware/make_executor.hpp"
#include "test_tasks.hpp"

namespace aerobat::middleware {
namespace {

using core::EventKind;
using core::kNsPerMs;
using core::TimeNs;
using test::CountingTask;

TEST(LockstepExecutor, ReportsExactlyTheInjectedDeadlineMisses) {
  LockstepExecutor exec;
  CountingTask victim(TaskConfig::make("victim", 20.0, 25.0));    // period 50 ms
  CountingTask control(TaskConfig::make("control", 25.0, 40.0));  // period 40 ms
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(control);
  exec.add(monitor);
  exec.injectOverrun("victim", 4, 30 * kNsPerMs);
  exec.run(2000 * kNsPerMs);

  const TaskStats& vs = *exec.findStats("victim");
  EXPECT_EQ(vs.cycles(), 40U);
  EXPECT_EQ(vs.deadlineMisses(), 10U);
  EXPECT_EQ(vs.overruns(), 0U);
  EXPECT_EQ(exec.findStats("control")->cycles(), 50U);
  EXPECT_EQ(exec.findStats("control")->deadlineMisses(), 0U);
  EXPECT_EQ(exec.findStats("monitor")->cycles(), 20U);
  EXPECT_EQ(vs.jitter().maxNs(), 0);

  const auto events = test::drainEvents(monitor);
  const auto misses = test::eventsOf(events, EventKind::kDeadlineMiss, "victim");
  ASSERT_EQ(misses.size(), 10U);
  for (std::size_t i = 0; i < misses.size(); ++i) {
    const std::uint64_t cycle = 4 * (i + 1);
    EXPECT_EQ(misses[i].cycle, cycle);
    EXPECT_EQ(misses[i].t_ns, static_cast<TimeNs>(cycle - 1) * 50 * kNsPerMs);
    EXPECT_DOUBLE_EQ(misses[i].value, 5.0);  // ms late, exactly
    EXPECT_EQ(misses[i].deadline_ns, 25 * kNsPerMs);
  }
  EXPECT_EQ(events.size(), 10U);  // nothing else
  EXPECT_EQ(victim.contractViolations(), 0);
}

TEST(LockstepExecutor, OverrunsSkipExactlyTheReleasesRunOver) {
  LockstepExecutor exec;
  CountingTask victim(TaskConfig::make("victim", 50.0, 20.0));  // period 20 ms
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(monitor);
  exec.injectOverrun("victim", 10, 50 * kNsPerMs);  // 2.5 periods: 2 releases skipped each time
  exec.run(2000 * kNsPerMs);

  // 100 grid slots; each group of 10 cycles uses 12 of them: 8 groups (96 slots) + 4 cycles.
  const TaskStats& vs = *exec.findStats("victim");
  EXPECT_EQ(vs.cycles(), 84U);
  EXPECT_EQ(vs.overruns(), 16U);
  EXPECT_EQ(vs.deadlineMisses(), 8U);
  const auto events = test::drainEvents(monitor);
  const auto overruns = test::eventsOf(events, EventKind::kOverrun, "victim");
  ASSERT_EQ(overruns.size(), 8U);
  for (std::size_t i = 0; i < overruns.size(); ++i) {
    EXPECT_EQ(overruns[i].cycle, 10 * (i + 1));
    EXPECT_DOUBLE_EQ(overruns[i].value, 2.0);
  }
  EXPECT_EQ(test::eventsOf(events, EventKind::kDeadlineMiss, "victim").size(), 8U);
  EXPECT_EQ(victim.contractViolations(), 0);
}

TEST(LockstepExecutor, AStallHitsOnlyTheFirstReleaseAtOrAfterItsTime) {
  LockstepExecutor exec;
  CountingTask victim(TaskConfig::make("victim", 100.0, 10.0));  // period 10 ms
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(monitor);
  // 505 ms is between releases: the one at 510 ms stalls for 300 ms (30 periods), once.
  exec.injectStall("victim", 505 * kNsPerMs, 300 * kNsPerMs);
  exec.run(2000 * kNsPerMs);

  const TaskStats& vs = *exec.findStats("victim");
  EXPECT_EQ(vs.deadlineMisses(), 1U);
  EXPECT_EQ(vs.overruns(), 29U);        // the releases from 520 to 800 ms
  EXPECT_EQ(vs.cycles(), 200U - 29U);
  const auto events = test::drainEvents(monitor);
  const auto misses = test::eventsOf(events, EventKind::kDeadlineMiss, "victim");
  ASSERT_EQ(misses.size(), 1U);
  EXPECT_EQ(misses[0].t_ns, 510 * kNsPerMs);
  EXPECT_EQ(misses[0].cycle, 52U);
  EXPECT_DOUBLE_EQ(misses[0].value, 290.0);  // ms late
  const auto overruns = test::eventsOf(events, EventKind::kOverrun, "victim");
  ASSERT_EQ(overruns.size(), 1U);
  EXPECT_DOUBLE_EQ(overruns[0].value, 29.0);
  EXPECT_EQ(victim.contractViolations(), 0);
}

TEST(LockstepExecutor, StallsAddUpOnOneCycleAndRejectBadArguments) {
  LockstepExecutor exec;
  CountingTask victim(TaskConfig::make("victim", 100.0, 10.0));
  DeadlineMonitor monitor(exec);
  exec.add(victim);
  exec.add(monitor);
  EXPECT_THROW(exec.injectStall("nope", 0, kNsPerMs), core::ConfigError);
  EXPECT_THROW(exec.injectStall("victim", -1, kNsPerMs), core::ConfigError);
  EXPECT_THROW(exec.injectStall("victim", 0, -1), core::ConfigError);
  exec.injectStall("victim", 100 * kNsPerMs, 15 * kNsPerMs);
  exec.injectStall("victim", 95 * kNsPerMs, 15 * kNsPerMs);  // both land on the release at 100 ms
  exec.run(500 * kNsPerMs);
  const auto misses = test::eventsOf(test::drainEvents(monitor), EventKind::kDeadlineMiss, "victim");
  ASSERT_EQ(misses.size(), 1U);
  EXPECT_EQ(misses[0].t_ns, 100 * kNsPerMs);
  EXPECT_DOUBLE_EQ(misses[0].value, 20.0);  // 30 ms, 10 ms deadline
}

/// Publishes its release time through a mailbox, in commit().
class Producer : public Task {
 public:
  Producer(TaskConfig c, Mailbox<TimeNs>& out, bool at_release)
      : Task(std::move(c)), out_(out), at_release_(at_release) {}
  void step(TimeNs t_release_ns) override { pending_ = t_release_ns; }
  void commit(TimeNs t_visible_ns) override {
    out_.write(pending_);
    visible_at_.emplace_back(pending_, t_visible_ns);
  }
  [[nodiscard]] bool outputsAtRelease() const noexcept override { return at_release_; }
  std::vector<std::pair<TimeNs, TimeNs>> visible_at_;  // (release, t_visible)

 private:
  Mailbox<TimeNs>& out_;
  bool at_release_;
  TimeNs pending_ = 0;
};

/// Records (its release, the latest producer value and generation) each cycle.
class Consumer : public Task {
 public:
  Consumer(TaskConfig c, Mailbox<TimeNs>& in) : Task(std::move(c)), in_(in) {}
  void step(TimeNs t_release_ns) override {
    const auto r = in_.read();
    seen_.push_back({t_release_ns, r.value, r.generation});
  }
  struct Seen {
    TimeNs t;
    TimeNs value;
    std::uint64_t generation;
    bool operator==(const Seen&) const = default;
  };
  std::vector<Seen> seen_;

 private:
  Mailbox<TimeNs>& in_;
};

TEST(LockstepExecutor, OutputsBecomeVisibleExactlyAtReleasePlusDeadline) {
  LockstepExecutor exec;
  Mailbox<TimeNs> box;
  Producer producer(TaskConfig::make("producer", 100.0, 4.0), box, false);  // period 10 ms
  Consumer consumer(TaskConfig::make("consumer", 1000.0, 1.0), box);        // every 1 ms
  // Added consumer first: visibility must not depend on add order across times.
  exec.add(consumer);
  exec.add(producer);
  exec.run(100 * kNsPerMs);

  ASSERT_EQ(consumer.seen_.size(), 100U);
  for (const auto& s : consumer.seen_) {
    if (s.t < 4 * kNsPerMs) {
      EXPECT_EQ(s.generation, 0U) << "t = " << s.t;
      continue;
    }
    // Latest producer release r with r + 4 ms <= t.
    const TimeNs r = (s.t - 4 * kNsPerMs) / (10 * kNsPerMs) * (10 * kNsPerMs);
    EXPECT_EQ(s.value, r) << "t = " << s.t;
    EXPECT_EQ(s.generation, static_cast<std::uint64_t>(r / (10 * kNsPerMs)) + 1) << "t = " << s.t;
  }
  ASSERT_EQ(producer.visible_at_.size(), 10U);
  for (const auto& [release, visible] : producer.visible_at_) EXPECT_EQ(visible, release + 4 * kNsPerMs);
}

TEST(LockstepExecutor, SensorOutputsAreVisibleAtTheirRelease) {
  LockstepExecutor exec;
  Mailbox<TimeNs> box;
  Producer sim(TaskConfig::make("sim", 100.0, 10.0), box, /*at_release=*/true);
  Consumer estimation(TaskConfig::make("estimation", 100.0, 10.0), box);
  exec.add(sim);  // tie order: the sim first
  exec.add(estimation);
  exec.run(100 * kNsPerMs);
  ASSERT_EQ(estimation.seen_.size(), 10U);
  for (const auto& s : estimation.seen_) EXPECT_EQ(s.value, s.t);
  for (const auto& [release, visible] : sim.visible_at_) EXPECT_EQ(visible, release);
}

TEST(LockstepExecutor, MissedDeadlineDelaysVisibilityToTheEndOfExecution) {
  LockstepExecutor exec;
  Mailbox<TimeNs> box;
  Producer producer(TaskConfig::make("producer", 20.0, 25.0), box, false);  // period 50 ms
  exec.add(producer);
  exec.injectOverrun("producer", 2, 30 * kNsPerMs);
  exec.run(200 * kNsPerMs);
  ASSERT_EQ(producer.visible_at_.size(), 4U);
  EXPECT_EQ(producer.visible_at_[0].second, 25 * kNsPerMs);
  EXPECT_EQ(producer.visible_at_[1].second, 50 * kNsPerMs + 30 * kNsPerMs);
  EXPECT_EQ(producer.visible_at_[2].second, 100 * kNsPerMs + 25 * kNsPerMs);
  EXPECT_EQ(producer.visible_at_[3].second, 150 * kNsPerMs + 30 * kNsPerMs);
}

/// A noisy two-stage chain whose output depends on every ordering decision.
struct NoisyChain {
  class Source : public Task {
   public:
    Source(TaskConfig c, Mailbox<double>& out)
        : Task(std::move(c)), out_(out), rng_(core::Rng::stream(42, "src")) {}
    void step(TimeNs t) override { pending_ = rng_.normal() + core::nsToSeconds(t); }
    void commit(TimeNs /*t*/) override { out_.write(pending_); }

   private:
    Mailbox<double>& out_;
    core::Rng rng_;
    double pending_ = 0.0;
  };
  class Sink : public Task {
   public:
    Sink(TaskConfig c, Mailbox<double>& in) : Task(std::move(c)), in_(in) {}
    void step(TimeNs t) override {
      const auto r = in_.read();
      out_.emplace_back(t, r.value * 0.5 + static_cast<double>(r.missed));
    }
    std::vector<std::pair<TimeNs, double>> out_;

   private:
    Mailbox<double>& in_;
  };

  std::vector<std::pair<TimeNs, double>> run() {
    LockstepExecutor exec;
    Mailbox<double> box;
    Source src(TaskConfig::make("source", 30.0, 20.0), box);
    Sink sink(TaskConfig::make("sink", 100.0, 5.0), box);
    DeadlineMonitor monitor(exec);
    exec.add(src);
    exec.add(sink);
    exec.add(monitor);
    exec.injectOverrun("source", 7, 45 * kNsPerMs);
    exec.run(3000 * kNsPerMs);
    return sink.out_;
  }
};

TEST(LockstepExecutor, IsDeterministic) {
  NoisyChain a;
  NoisyChain b;
  const auto first = a.run();
  const auto second = b.run();
  ASSERT_EQ(first.size(), 300U);
  EXPECT_EQ(first, second);  // bit-identical doubles
}

TEST(LockstepExecutor, RequestStopFromAnotherThreadEndsRunAndFinishesOnce) {
  LockstepExecutor exec;
  CountingTask a(TaskConfig::make("a", 1000.0, 1.0));
  CountingTask b(TaskConfig::make("b", 10.0, 50.0));
  std::vector<std::string> finish_order;
  a.logFinishTo(&finish_order);
  b.logFinishTo(&finish_order);
  exec.add(a);
  exec.add(b);
  std::thread stopper([&] {
    while (exec.clock().now() < 5 * core::kNsPerSec)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    exec.requestStop();
  });
  exec.run(Executor::kRunForever);
  stopper.join();
  EXPECT_GE(a.steps(), 5000U);
  EXPECT_EQ(a.steps(), a.commits());  // pending commits were flushed
  EXPECT_EQ(b.steps(), b.commits());
  EXPECT_EQ(a.finishes(), 1);
  EXPECT_EQ(b.finishes(), 1);
  EXPECT_EQ(finish_order, (std::vector<std::string>{"a", "b"}));
}

TEST(LockstepExecutor, TaskExceptionStopsTheRunAndIsRethrown) {
  LockstepExecutor exec;
  CountingTask bad(TaskConfig::make("bad", 100.0, 10.0));
  CountingTask good(TaskConfig::make("good", 100.0, 10.0));
  bad.throwAtStep(5);
  exec.add(bad);
  exec.add(good);
  EXPECT_THROW(exec.run(Executor::kRunForever), std::runtime_error);
  EXPECT_EQ(bad.steps(), 5U);
  EXPECT_EQ(bad.commits(), 4U);  // the failed step is not committed
  EXPECT_EQ(good.steps(), good.commits());
  EXPECT_EQ(bad.finishes(), 1);
  EXPECT_EQ(good.finishes(), 1);
}

TEST(LockstepExecutor, VirtualClockFollowsEvents) {
  LockstepExecutor exec;
  /// Checks that the clock reads the release time in step() and t_visible in commit().
  class ClockProbe : public Task {
   public:
    ClockProbe(TaskConfig c, const Clock& clock) : Task(std::move(c)), clock_(clock) {}
    void step(TimeNs t) override { bad_ += clock_.now() != t; }
    void commit(TimeNs t) override { bad_ += clock_.now() != t; }
    int bad_ = 0;

   private:
    const Clock& clock_;
  };
  ClockProbe probe(TaskConfig::make("probe", 100.0, 3.0), exec.clock());
  exec.add(probe);
  exec.run(kNsPerMs * 100);
  EXPECT_EQ(probe.bad_, 0);
  EXPECT_EQ(exec.kind(), "lockstep");
}

/// Burns `spin_ms` of its thread's CPU time on every `every`-th step (a step made slower than
/// its deadline), nothing otherwise.
class SpinningTask final : public Task {
 public:
  SpinningTask(TaskConfig config, std::uint64_t every, double spin_ms)
      : Task(std::move(config)), every_(every), spin_ns_(static_cast<TimeNs>(spin_ms * kNsPerMs)) {}
  void step(TimeNs /*t_release_ns*/) override {
    if (++steps_ % every_ != 0) return;
    const TimeNs t0 = ThreadCpuClock::rawNs();
    while (ThreadCpuClock::rawNs() - t0 < spin_ns_) {
    }
  }
  void commit(TimeNs /*t_visible_ns*/) override {}

 private:
  std::uint64_t every_;
  TimeNs spin_ns_;
  std::uint64_t steps_ = 0;
};

TEST(LockstepExecutor, MeasuredExecTimeMissesTheDeadlinesOfSlowSteps) {
  // Period 50 ms, deadline 10 ms; every 2nd step takes 15 ms of CPU.
  for (const ExecTime mode : {ExecTime::kInjected, ExecTime::kMeasured}) {
    LockstepExecutor exec(mode);
    EXPECT_EQ(exec.execTime(), mode);
    SpinningTask slow(TaskConfig::make("slow", 20.0, 10.0), 2, 15.0);
    DeadlineMonitor monitor(exec);
    exec.add(slow);
    exec.add(monitor);
    exec.run(1000 * kNsPerMs);
    const TaskStats& st = *exec.findStats("slow");
    EXPECT_EQ(st.cycles(), 20U);
    EXPECT_EQ(st.overruns(), 0U);  // 15 ms < the 50 ms period
    const auto misses = test::eventsOf(test::drainEvents(monitor), EventKind::kDeadlineMiss, "slow");
    if (mode == ExecTime::kInjected) {
      EXPECT_EQ(st.deadlineMisses(), 0U);  // virtual time knows only injected time
      EXPECT_TRUE(misses.empty());
    } else {
      EXPECT_EQ(st.deadlineMisses(), 10U);  // exactly the slow steps: CPU time ignores preemption
      ASSERT_EQ(misses.size(), 10U);
      for (std::size_t i = 0; i < misses.size(); ++i) {
        EXPECT_EQ(misses[i].cycle, 2 * (i + 1));
        EXPECT_GE(misses[i].value, 5.0);  // ms late: at least 15 - 10
      }
    }
  }
}

TEST(LockstepExecutor, MeasuredExecTimeOverrunsSkipReleases) {
  // Period 50 ms: a 120 ms step on every 5th cycle runs over the next two releases.
  LockstepExecutor exec(ExecTime::kMeasured);
  SpinningTask slow(TaskConfig::make("slow", 20.0, 50.0), 5, 120.0);
  exec.add(slow);
  exec.run(2000 * kNsPerMs);
  const TaskStats& st = *exec.findStats("slow");
  // Groups of 5 cycles over 7 grid slots (350 ms): 4 fast ones and a slow one that ends in
  // (100, 150) ms after its release, so it misses its deadline and the releases at +50 and
  // +100 ms are skipped. Six groups start before 2 s (the last slow step at 1950 ms).
  EXPECT_EQ(st.cycles(), 30U);
  EXPECT_EQ(st.deadlineMisses(), 6U);
  EXPECT_EQ(st.overruns(), 12U);
}

TEST(LockstepExecutor, ChosenByNameAtRunTime) {
  EXPECT_EQ(makeExecutor("lockstep")->kind(), "lockstep");
  EXPECT_EQ(makeExecutor("realtime")->kind(), "realtime");
  EXPECT_THROW(static_cast<void>(makeExecutor("wallclock")), core::ConfigError);
  const auto measured = makeExecutor("lockstep", {}, ExecTime::kMeasured);
  EXPECT_EQ(dynamic_cast<const LockstepExecutor&>(*measured).execTime(), ExecTime::kMeasured);
}

}  // namespace
}  // namespace aerobat::middleware
