#pragma once
/// \file task_stats.hpp
/// Per-task timing statistics (DESIGN.md §4), the same for every task and named after it:
/// cycles, execution time p50/p99/max, release jitter (start - scheduled release),
/// deadline misses (execution ended after release + deadline) and overruns (releases
/// skipped because a step ran past them; see release_grid.hpp for the skip policy).
///
/// Threads: the record*() methods from the task's executor thread only; every reader from any
/// thread, lock-free (relaxed atomics, monotonic counters). No allocation per cycle.

#include <atomic>
#include <cstdint>
#include <string>

#include "aerobat/core/time.hpp"
#include "aerobat/middleware/latency_histogram.hpp"
#include "aerobat/middleware/task_config.hpp"

namespace aerobat::middleware {

/// A copy of one task's statistics: the fields of summary.json's `tasks.<name>` block plus
/// a few extras.
struct TaskStatsSnapshot {
  std::string name;
  double rate_hz = 0.0;
  double deadline_ms = 0.0;
  std::uint64_t cycles = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t overruns = 0;  ///< releases skipped
  double exec_p50_us = 0.0;
  double exec_p99_us = 0.0;
  double exec_max_us = 0.0;
  double jitter_p99_us = 0.0;
  double jitter_max_us = 0.0;  ///< extra, not required by summary.json
};

/// `{"rate_hz":..,"deadline_ms":..,"cycles":..,...}` (one task's summary.json object; nlohmann).
[[nodiscard]] std::string toJson(const TaskStatsSnapshot& s);

/// Lock-free statistics of one task.
class TaskStats {
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  explicit TaskStats(const TaskConfig& config)
      : name_(config.name), rate_hz_(config.rateHz()), deadline_ns_(config.deadline_ns) {}
  TaskStats(const TaskStats&) = delete;
  TaskStats& operator=(const TaskStats&) = delete;
  TaskStats(TaskStats&&) = delete;
  TaskStats& operator=(TaskStats&&) = delete;

  /// Executor thread. One finished cycle.
  void recordCycle(core::TimeNs jitter_ns, core::TimeNs exec_ns, bool deadline_missed) noexcept {
    jitter_.record(jitter_ns);
    exec_.record(exec_ns);
    if (deadline_missed) bump(deadline_misses_, 1);
    bump(cycles_, 1);
  }
  /// Executor thread. `skipped` releases were skipped after a long step.
  void recordOverruns(std::uint64_t skipped) noexcept { bump(overruns_, skipped); }

  /// Any thread.
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t deadlineMisses() const noexcept {
    return deadline_misses_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  [[nodiscard]] const LatencyHistogram& execTime() const noexcept { return exec_; }
  [[nodiscard]] const LatencyHistogram& jitter() const noexcept { return jitter_; }
  [[nodiscard]] TaskStatsSnapshot snapshot() const;

 private:
  // Single writer: plain load + store rather than a locked read-modify-write.
  static void bump(std::atomic<std::uint64_t>& counter, std::uint64_t n) noexcept {
    counter.store(counter.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }

  const std::string name_;
  const double rate_hz_;
  const core::TimeNs deadline_ns_;
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> deadline_misses_{0};
  std::atomic<std::uint64_t> overruns_{0};
  LatencyHistogram exec_;
  LatencyHistogram jitter_;
};

}  // namespace aerobat::middleware
