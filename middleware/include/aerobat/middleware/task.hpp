#pragma once
/// \file task.hpp
/// A periodic task: the scheduled wrapper around an algorithm (STYLE.md rule 1). The
/// executors call step() at each release and commit() when its outputs may become visible.
///
/// Output visibility (DESIGN.md §4): a task computes in step() and publishes to its channels
/// only in commit().
///  - RealtimeExecutor: commit() right after step() on the task's own thread.
///  - LockstepExecutor: commit() at virtual time release + max(deadline, virtual execution
///    time), so lockstep never uses a result earlier than real time could; for a task whose
///    outputsAtRelease() is true (the sim: sensors sample the world at the release instant)
///    at release + virtual execution time (normally the release itself).
/// Both executors guarantee commit() of cycle k happens before step() of cycle k+1, so a
/// task can keep its pending output in members between the two calls.
///
/// Threads: step() and commit() are called by the executor thread that owns the task (one
/// thread for all tasks in lockstep); finish() on the thread that called run(), after all
/// executor threads have joined.

#include <string>
#include <utility>

#include "aerobat/core/time.hpp"
#include "aerobat/middleware/task_config.hpp"

namespace aerobat::middleware {

/// Base class of every periodic task.
class Task {
 public:
  /// Throws core::ConfigError if `config` is invalid.
  explicit Task(TaskConfig config) : config_(std::move(config)) { config_.validate(); }
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;
  Task(Task&&) = delete;
  Task& operator=(Task&&) = delete;

  /// Any thread.
  [[nodiscard]] const TaskConfig& config() const noexcept { return config_; }
  [[nodiscard]] const std::string& name() const noexcept { return config_.name; }

  /// Compute one cycle. `t_release_ns` is the scheduled release in run-time ns (ns since the
  /// executor's epoch; virtual time in lockstep). No locks, no blocking I/O, no per-cycle
  /// allocation where avoidable. An exception stops the executor (run() rethrows it).
  virtual void step(core::TimeNs t_release_ns) = 0;

  /// Publish the outputs computed by the last step(). `t_visible_ns` is the run time at
  /// which they become visible (stamp t_publish with it).
  virtual void commit(core::TimeNs t_visible_ns) { (void)t_visible_ns; }

  /// True if this task's outputs are visible at its release (sensor sampling) rather than at
  /// release + deadline; only the lockstep executor uses it.
  [[nodiscard]] virtual bool outputsAtRelease() const noexcept { return false; }

  /// Called once after all executor threads stopped, in the order tasks were added: flush
  /// final outputs.
  virtual void finish() {}

 private:
  TaskConfig config_;
};

}  // namespace aerobat::middleware
