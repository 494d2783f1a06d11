#pragma once
/// \file lockstep_executor.hpp
/// Virtual-time executor (DESIGN.md §4): every task on the calling thread, as fast as the
/// CPU allows, deterministic for a given task set (same calls, same order, same times).
///
/// Events in virtual time: each task's releases (grid t_k = k * period, overrun policy of
/// release_grid.hpp) and its commits. A release calls step(t_release); the commit follows at
///   release + max(deadline, virtual exec)      normal tasks (never earlier than real time)
///   release + virtual exec                     tasks whose outputsAtRelease() is true
/// Virtual execution time (ExecTime):
/// - kInjected (the default): the injected extra time of that cycle (injectOverrun,
///   injectStall), else 0,
///   so injected misses (virtual exec > deadline) and overruns are exact and a run is
///   bit-identical on any machine.
/// - kMeasured (`--exec-time measured`): the thread CPU time step() took on this machine
///   (CLOCK_THREAD_CPUTIME_ID) plus the injected time, so a step slower than its deadline
///   commits late, counts a miss and skips releases as it would in real time. The price is
///   bit-identity (times vary from run to run), and contention between tasks sharing a CPU is
///   not modelled: every step runs alone on the calling thread. Order at equal
/// times: all commits first, then releases; among commits or among releases, add order. So
/// an output committed at t is seen by every task released at t, and a sim task added first
/// feeds the tasks released with it. Jitter is 0; the execution-time histogram records the
/// measured wall time of step() + commit() plus the injected time (informational).
/// Statistics and miss records of a cycle are written at its commit.

#include <cstdint>
#include <string_view>

#include "aerobat/middleware/clock.hpp"
#include "aerobat/middleware/executor.hpp"

namespace aerobat::middleware {

/// What a cycle's virtual execution time is (see the file comment).
enum class ExecTime : std::uint8_t { kInjected, kMeasured };

/// Single-threaded, deterministic, virtual-time executor.
class LockstepExecutor final : public Executor {
 public:
  explicit LockstepExecutor(ExecTime exec_time = ExecTime::kInjected) noexcept : exec_time_(exec_time) {}
  [[nodiscard]] ExecTime execTime() const noexcept { return exec_time_; }

  /// Main thread, once. Processes events until virtual `duration_ns` (releases at or after it
  /// do not happen) or requestStop(); commits still pending then are flushed in time order;
  /// then finish() on every task in add order.
  void run(core::TimeNs duration_ns) override;

  /// Virtual time: the time of the event being processed.
  [[nodiscard]] const Clock& clock() const noexcept override { return clock_; }
  [[nodiscard]] core::TimeNs epochNs() const noexcept override { return 0; }
  [[nodiscard]] std::string_view kind() const noexcept override { return "lockstep"; }

 private:
  struct Pending;  // per-task cycle state (lockstep_executor.cpp)

  /// step() of the next release of `s`; schedules its commit. False if step() threw.
  bool releaseCycle(Slot& s, Pending& p);
  /// commit() of the cycle `p` awaits and its accounting. False if commit() threw.
  bool commitCycle(Slot& s, Pending& p);

  SimClock clock_;
  ExecTime exec_time_ = ExecTime::kInjected;
};

}  // namespace aerobat::middleware
