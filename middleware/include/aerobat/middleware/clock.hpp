#pragma once
/// \file clock.hpp
/// Clocks passed to tasks so that real time and virtual (lockstep) time share code
/// (STYLE.md: agilib's clock-passed-in). Only middleware reads the system clock.
///
/// Threads: now() may be called from any thread on every clock here.

#include <atomic>
#include <ctime>

#include "aerobat/core/time.hpp"
#include "aerobat/core/wall_clock.hpp"

namespace aerobat::middleware {

/// Source of run time in nanoseconds.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time in ns. Any thread.
  [[nodiscard]] virtual core::TimeNs now() const noexcept = 0;
};

/// CLOCK_MONOTONIC, shifted by an epoch: now() = monotonic - epoch. With epoch 0 it reads
/// raw CLOCK_MONOTONIC stamps; the realtime executor sets its epoch at the start of a run so
/// that run time starts near 0. Also the core::WallClock an algorithm with a time budget is
/// handed (the planner's caps and timings): nowNs() = now().
class MonotonicClock final : public Clock, public core::WallClock {
  static_assert(std::atomic<core::TimeNs>::is_always_lock_free);

 public:
  explicit MonotonicClock(core::TimeNs epoch_ns = 0) noexcept : epoch_ns_(epoch_ns) {}

  [[nodiscard]] core::TimeNs now() const noexcept override {
    return rawNs() - epoch_ns_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] core::TimeNs nowNs() const noexcept override { return now(); }
  /// Absolute CLOCK_MONOTONIC epoch of this clock. Any thread.
  [[nodiscard]] core::TimeNs epochNs() const noexcept { return epoch_ns_.load(std::memory_order_relaxed); }
  /// Owner only, before other threads read the clock (thread start publishes it).
  void setEpochNs(core::TimeNs epoch_ns) noexcept { epoch_ns_.store(epoch_ns, std::memory_order_relaxed); }

  /// Raw CLOCK_MONOTONIC in ns. Any thread.
  [[nodiscard]] static core::TimeNs rawNs() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<core::TimeNs>(ts.tv_sec) * core::kNsPerSec + ts.tv_nsec;
  }

 private:
  std::atomic<core::TimeNs> epoch_ns_;
};

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID): the lockstep executor's measured
/// execution time, and the planner's budget clock under `--exec-time measured`, so its caps
/// count the CPU a step takes on this machine, not the wall time of a loaded one.
class ThreadCpuClock final : public core::WallClock {
 public:
  [[nodiscard]] core::TimeNs nowNs() const noexcept override { return rawNs(); }
  /// Raw CPU time of the calling thread in ns. Any thread (each reads its own).
  [[nodiscard]] static core::TimeNs rawNs() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<core::TimeNs>(ts.tv_sec) * core::kNsPerSec + ts.tv_nsec;
  }
};

/// Virtual time, advanced by the lockstep executor; starts at 0.
class SimClock final : public Clock {
  static_assert(std::atomic<core::TimeNs>::is_always_lock_free);

 public:
  [[nodiscard]] core::TimeNs now() const noexcept override { return now_ns_.load(std::memory_order_acquire); }
  /// The thread that drives virtual time (the lockstep executor) only.
  void set(core::TimeNs t_ns) noexcept { now_ns_.store(t_ns, std::memory_order_release); }

 private:
  std::atomic<core::TimeNs> now_ns_{0};
};

}  // namespace aerobat::middleware
