#pragma once
/// \file executor.hpp
/// Common interface of the two executors (DESIGN.md §4), so the app picks `realtime` or
/// `lockstep` at run time and wires the same tasks either way:
///
///   RealtimeExecutor exec;                    // or LockstepExecutor
///   exec.add(sim); exec.add(estimation); ...  // tie order in lockstep = add order
///   DeadlineMonitor monitor(exec);            // reads every task's stats and miss queue
///   exec.add(monitor); exec.add(telemetry);   // monitor before its events' consumer
///   exec.injectOverrun("planning", 10, 300 * kNsPerMs);   // optional fault injection
///   exec.run(secondsToNs(60));                // blocks; Ctrl-C handler calls requestStop()
///
/// Both share the release grid and overrun policy (release_grid.hpp), the statistics
/// (task_stats.hpp) and the per-task miss queues read by the DeadlineMonitor.
///
/// Threads: add(), injectOverrun(), injectStall(), setStartedCallback() and run() from one controlling
/// thread (the "main" thread), before/for the run; requestStop() and stopRequested() from any
/// thread or a signal handler; the read accessors (task(), stats(), snapshots()) from any
/// thread once the tasks are added; missQueue(i) is consumed by exactly one consumer (the
/// DeadlineMonitor).

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "aerobat/core/time.hpp"
#include "aerobat/middleware/clock.hpp"
#include "aerobat/middleware/miss_record.hpp"
#include "aerobat/middleware/release_grid.hpp"
#include "aerobat/middleware/spsc_queue.hpp"
#include "aerobat/middleware/task.hpp"
#include "aerobat/middleware/task_stats.hpp"

namespace aerobat::middleware {

/// Base class of RealtimeExecutor and LockstepExecutor.
class Executor {
  static_assert(std::atomic<bool>::is_always_lock_free, "requestStop() must be async-signal-safe");

 public:
  static constexpr std::size_t kMissQueueCapacity = 256;
  using MissQueue = SpscQueue<MissRecord, kMissQueueCapacity>;
  /// run(kRunForever) runs until requestStop().
  static constexpr core::TimeNs kRunForever = std::numeric_limits<core::TimeNs>::max();

  Executor() = default;
  virtual ~Executor() = default;
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;
  Executor(Executor&&) = delete;
  Executor& operator=(Executor&&) = delete;

  /// Main thread, before run(). Registers `task`, which must outlive the executor. Throws
  /// core::ConfigError for a duplicate name, std::logic_error once run() started.
  void add(Task& task);

  /// Main thread, before run(). Fault injection: task `task_name` spends `extra_ns` more
  /// inside its measured execution window (after step(), before commit()) on every
  /// `every_k`-th cycle, cycles counted from 1 (cycles k, 2k, ...). Realtime sleeps that
  /// long; lockstep adds it as virtual execution time, so the misses and overruns it causes
  /// are exact. Throws core::ConfigError for an unknown task, every_k == 0 or extra_ns < 0.
  void injectOverrun(const std::string& task_name, std::uint64_t every_k, core::TimeNs extra_ns);

  /// Main thread, before run(). Fault injection, once: the first cycle of `task_name` released
  /// at or after run time `at_ns` spends `extra_ns` more in its execution window, as
  /// injectOverrun's cycles do (realtime sleeps, lockstep adds virtual time). Several stalls
  /// of one task add up when they fall on one cycle. Throws core::ConfigError for an unknown
  /// task or a negative time.
  void injectStall(const std::string& task_name, core::TimeNs at_ns, core::TimeNs extra_ns);

  /// Main thread, before run(). `callback(*this)` runs once on the run() thread when every
  /// task's thread is set up and before the first release: print setupReport() there.
  void setStartedCallback(std::function<void(const Executor&)> callback);

  /// Main thread, once. Runs every task from run time 0 until `duration_ns` (releases at or
  /// after it do not happen) or requestStop(); then calls finish() on every task in add
  /// order. Rethrows the first exception a task threw (after stopping and finishing).
  virtual void run(core::TimeNs duration_ns) = 0;

  /// Any thread, async-signal-safe (one lock-free atomic store): ask run() to end soon. A
  /// step in progress completes (and commits); no new release starts.
  void requestStop() noexcept { stop_requested_.store(true, std::memory_order_release); }
  [[nodiscard]] bool stopRequested() const noexcept {
    return stop_requested_.load(std::memory_order_acquire);
  }

  /// Run-time clock tasks may read: ns since the epoch (realtime) or virtual time (lockstep).
  [[nodiscard]] virtual const Clock& clock() const noexcept = 0;
  /// CLOCK_MONOTONIC value of run time 0 (absolute stamp = epochNs() + run time); 0 in lockstep.
  [[nodiscard]] virtual core::TimeNs epochNs() const noexcept = 0;
  /// "realtime" or "lockstep" (summary.json's `clock`).
  [[nodiscard]] virtual std::string_view kind() const noexcept = 0;
  /// Lines describing what real-time set-up succeeded or why it was refused; complete once
  /// the started callback ran.
  [[nodiscard]] const std::vector<std::string>& setupReport() const noexcept { return setup_report_; }

  [[nodiscard]] std::size_t taskCount() const noexcept { return slots_.size(); }
  [[nodiscard]] const Task& task(std::size_t i) const { return *slots_.at(i)->task; }
  [[nodiscard]] const TaskStats& stats(std::size_t i) const { return slots_.at(i)->stats; }
  /// nullptr when there is no task of that name.
  [[nodiscard]] const TaskStats* findStats(std::string_view name) const noexcept;
  /// One snapshot per task, in add order.
  [[nodiscard]] std::vector<TaskStatsSnapshot> snapshots() const;
  /// Per-task queue of deadline misses and overruns. Producer: the task's executor thread;
  /// consumer: one reader (the DeadlineMonitor). A full queue drops the record and counts it
  /// in rejectedPushes(); the statistics still count the miss.
  [[nodiscard]] MissQueue& missQueue(std::size_t i) { return slots_.at(i)->misses; }

 protected:
  /// Everything the executors keep per task.
  struct Slot {
    explicit Slot(Task& t) : task(&t), stats(t.config()), grid(t.config().period_ns) {}
    Task* task;
    TaskStats stats;
    MissQueue misses;
    ReleaseGrid grid;
    std::uint64_t inject_every = 0;  ///< 0: no injection
    core::TimeNs inject_extra_ns = 0;
    struct Stall {
      core::TimeNs at_ns = 0;
      core::TimeNs extra_ns = 0;
    };
    std::vector<Stall> stalls;     ///< injectStall, by at_ns
    std::size_t next_stall = 0;    ///< first stall not yet taken (the task's executor thread)
    std::exception_ptr error;  ///< first exception of this task's thread
  };

  [[nodiscard]] Slot& slot(std::size_t i) noexcept { return *slots_[i]; }

  /// Executor thread of `s`. Extra execution time injected into `cycle` (1-based) of `s`,
  /// released at `t_release_ns`: its overrun injection and the stalls due (taken, once); 0 for
  /// most cycles.
  [[nodiscard]] static core::TimeNs takeInjectedNs(Slot& s, std::uint64_t cycle, core::TimeNs t_release_ns) noexcept {
    core::TimeNs extra = (s.inject_every != 0 && cycle % s.inject_every == 0) ? s.inject_extra_ns : 0;
    for (; s.next_stall < s.stalls.size() && s.stalls[s.next_stall].at_ns <= t_release_ns; ++s.next_stall) {
      extra += s.stalls[s.next_stall].extra_ns;
    }
    return extra;
  }

  /// Executor thread of `s`. Accounts one finished cycle (statistics, miss and overrun
  /// records) and returns where the next release goes (skip policy of release_grid.hpp).
  /// `t_start_ns`/`t_end_ns` bound the execution in run time; `exec_ns` feeds the histogram.
  NextRelease completeCycle(Slot& s, std::uint64_t cycle, std::int64_t index, core::TimeNs t_start_ns,
                            core::TimeNs t_end_ns, core::TimeNs exec_ns) noexcept;

  /// Main thread: mark the run as started (throws std::logic_error the second time).
  void beginRun();
  /// Main thread: set the report and call the started callback.
  void announceStarted(std::vector<std::string> report);
  /// Main thread, after all executor threads joined: finish() every task in add order, then
  /// rethrow the first task exception (from the run, else from finish()).
  void finishAll();

 private:
  std::vector<std::unique_ptr<Slot>> slots_;
  std::atomic<bool> stop_requested_{false};
  bool started_ = false;
  std::function<void(const Executor&)> started_callback_;
  std::vector<std::string> setup_report_;
};

}  // namespace aerobat::middleware
