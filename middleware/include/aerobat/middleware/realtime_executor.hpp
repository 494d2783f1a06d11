#pragma once
/// \file realtime_executor.hpp
/// One thread per task, released at absolute times (DESIGN.md §4).
///
/// Each task gets a thread named `ab-<name>` that tries SCHED_FIFO at the task's priority
/// and pinning to its CPU; the process tries mlockall(MCL_CURRENT | MCL_FUTURE). The run also
/// holds /dev/cpu_dma_latency at 0 us like cyclictest (CpuLatencyRequest), and every task
/// thread gets a 1 ns timer slack (the 50 us default would delay default-policy wake-ups).
/// Each attempt is reported (setupReport(), threadSetup(), memoryLock()); a refusal means the run
/// continues without it. Releases are on the grid t_k = k * period in run time, slept to
/// with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) so periods never drift; run time is
/// ns since epochNs(), CLOCK_MONOTONIC when the run started (all tasks release together at
/// run time 0). commit() follows step() on the task's thread; the execution window measured
/// for the statistics is step() + injected extra + commit(). Overruns: release_grid.hpp.

#include <cstdint>
#include <latch>
#include <string>
#include <thread>
#include <vector>

#include "aerobat/middleware/clock.hpp"
#include "aerobat/middleware/executor.hpp"
#include "aerobat/middleware/thread_setup.hpp"

namespace aerobat::middleware {

/// Options of the realtime executor, with defaults.
struct RealtimeExecutorOptions {
  bool lock_memory = true;                          ///< try mlockall (see tryLockAllMemory())
  bool use_priorities = true;                       ///< try SCHED_FIFO for tasks with priority > 0
  bool use_affinity = true;                         ///< pin tasks with cpu >= 0
  int cpu_dma_latency_us = 0;                       ///< hold /dev/cpu_dma_latency at this; -1: don't
  core::TimeNs start_lead_ns = 2 * core::kNsPerMs;  ///< epoch = now + lead once threads are ready
  core::TimeNs stop_poll_ns = 20 * core::kNsPerMs;  ///< longest sleep between stop checks
};

/// Thread-per-task executor in real (monotonic) time.
class RealtimeExecutor final : public Executor {
 public:
  explicit RealtimeExecutor(RealtimeExecutorOptions options = {});
  ~RealtimeExecutor() override;

  /// Main thread, once. Blocks until `duration_ns` of run time passed or requestStop();
  /// then joins all threads and calls finish() on every task in add order.
  void run(core::TimeNs duration_ns) override;

  [[nodiscard]] const Clock& clock() const noexcept override { return clock_; }
  [[nodiscard]] core::TimeNs epochNs() const noexcept override { return clock_.epochNs(); }
  [[nodiscard]] std::string_view kind() const noexcept override { return "realtime"; }

  /// Per task, in add order; valid once the started callback ran.
  [[nodiscard]] const std::vector<ThreadSetupResult>& threadSetup() const noexcept { return thread_setup_; }
  [[nodiscard]] const MemoryLockResult& memoryLock() const noexcept { return memory_lock_; }
  [[nodiscard]] const RealtimeExecutorOptions& options() const noexcept { return options_; }

 private:
  /// One thread per task: set-up, report, wait for `go`, then taskLoop().
  std::vector<std::thread> startThreads(core::TimeNs duration_ns, std::latch& ready, std::latch& go);
  /// Release started threads into an immediate stop and join them.
  void abortStart(std::vector<std::thread>& threads, std::latch& go);
  void taskLoop(std::size_t i, core::TimeNs duration_ns);
  /// Sleep until absolute monotonic `t_abs_ns` in chunks of at most stop_poll_ns; false if a
  /// stop was requested first.
  [[nodiscard]] bool sleepUntil(core::TimeNs t_abs_ns) const noexcept;

  RealtimeExecutorOptions options_;
  MonotonicClock clock_;
  std::vector<ThreadSetupResult> thread_setup_;
  MemoryLockResult memory_lock_;
};

}  // namespace aerobat::middleware
