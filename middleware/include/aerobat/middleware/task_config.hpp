#pragma once
/// \file task_config.hpp
/// Timing and placement of one periodic task (DESIGN.md §4: rates, deadlines, priorities and
/// CPUs are mission data, `tasks: {<name>: {rate_hz, deadline_ms, priority, cpu}}`).

#include <string>

#include "aerobat/core/config.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::middleware {

/// Options of one task, with defaults; validated on load.
struct TaskConfig {
  std::string name;                                ///< task name, e.g. "planning" (<= 15 chars)
  core::TimeNs period_ns = 10 * core::kNsPerMs;    ///< release period
  core::TimeNs deadline_ns = 10 * core::kNsPerMs;  ///< relative deadline, in (0, period]
  int priority = 0;                                ///< SCHED_FIFO 1..99; 0 = don't try
  int cpu = -1;                                    ///< CPU to pin to; -1 = no affinity

  /// Longest name: Event::task holds 15 characters plus NUL.
  static constexpr std::size_t kMaxNameLength = 15;

  /// A config from a rate and a deadline. Throws core::ConfigError (via validate()).
  [[nodiscard]] static TaskConfig make(const std::string& name, double rate_hz, double deadline_ms,
                                       int priority = 0, int cpu = -1);

  /// Read `tasks_node.<name>` = {rate_hz, deadline_ms, priority, cpu}, every key optional
  /// with `defaults` as fallback. When rate_hz is given but deadline_ms is not, the deadline
  /// is min(default deadline, new period). Throws core::ConfigError naming the file and key:
  /// rate_hz > 0 (up to 100 kHz), deadline_ms in (0, period], priority 0..99,
  /// cpu -1..nproc-1.
  [[nodiscard]] static TaskConfig fromConfig(const core::ConfigNode& tasks_node, const std::string& name,
                                             const TaskConfig& defaults);

  /// Throw core::ConfigError unless name is 1..15 chars, period > 0, 0 < deadline <= period,
  /// priority in 0..99 and cpu in -1..nproc-1.
  void validate() const;

  [[nodiscard]] double rateHz() const noexcept { return 1e9 / static_cast<double>(period_ns); }
  [[nodiscard]] double deadlineMs() const noexcept { return core::nsToMs(deadline_ns); }
  /// One line for the start-up print, e.g. "planning: 5 Hz, deadline 200 ms, prio 0, cpu -1".
  [[nodiscard]] std::string describe() const;
};

/// Number of online CPUs (sysconf), at least 1.
[[nodiscard]] int onlineCpuCount() noexcept;

}  // namespace aerobat::middleware
