#pragma once
/// \file deadline_monitor.hpp
/// The `monitor` task (DESIGN.md §4, default 10 Hz): turns every deadline miss and overrun
/// into a core::Event for telemetry and produces summary.json's `tasks` block.
///
/// Executor threads push one MissRecord per miss/overrun into their task's own SpscQueue
/// (Executor::missQueue), so every event keeps its task and cycle and no executor thread
/// ever formats text or waits. Each monitor step drains those queues (up to
/// kMaxEventsPerCycle events; the rest wait for the next cycle) into a staging buffer
/// allocated up front; commit() pushes the staged events into events(). Full queues are
/// counted, never waited on: a full per-task queue raises a kQueueFull event with the
/// number of records lost, a full events() queue counts in eventsDropped().
///
/// Events: kDeadlineMiss {t_ns = release, task, cycle, exec_ns, deadline_ns, value = ms
/// late (end - release - deadline)}; kOverrun {t_ns = release of the long cycle, task,
/// cycle, exec_ns, deadline_ns, value = releases skipped}, one event per long cycle (the
/// overruns statistic counts the skipped releases); kQueueFull {task, value = records lost}.
///
/// Wiring: construct with the executor, add() it after the tasks it watches may be added
/// (it discovers tasks at its first step) and before the task that consumes events(), so
/// that at the end its finish() (which drains what is left) runs before the consumer's.
///
/// Threads: step()/commit() on the monitor's executor thread; finish() on the run() thread;
/// events() has one consumer (telemetry, or the main thread after run()); tasksJson(),
/// eventsDropped() and missRecordsDropped() from any thread.

#include <cstdint>
#include <string>
#include <vector>

#include "aerobat/core/event.hpp"
#include "aerobat/middleware/executor.hpp"
#include "aerobat/middleware/spsc_queue.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::middleware {

/// Deadline/overrun monitor task.
class DeadlineMonitor final : public Task {
 public:
  static constexpr std::size_t kEventCapacity = 1024;
  static constexpr std::size_t kMaxEventsPerCycle = 256;
  using EventQueue = SpscQueue<core::Event, kEventCapacity>;

  /// "monitor", 10 Hz, deadline 100 ms, no priority, any CPU.
  [[nodiscard]] static TaskConfig defaultConfig();

  explicit DeadlineMonitor(Executor& executor, TaskConfig config = defaultConfig());

  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  /// Drains every record left after the run into events().
  void finish() override;

  /// Deadline-miss, overrun and queue-full events; one consumer thread.
  [[nodiscard]] EventQueue& events() noexcept { return events_; }
  /// Any thread. Events lost because events() was full.
  [[nodiscard]] std::uint64_t eventsDropped() const noexcept { return events_.rejectedPushes(); }
  /// Any thread. Miss records lost because a task's miss queue was full.
  [[nodiscard]] std::uint64_t missRecordsDropped() const;
  /// Any thread. summary.json's `tasks` value: {"<name>": {rate_hz, deadline_ms, cycles, ...}}.
  [[nodiscard]] std::string tasksJson() const;

  /// The event for one record of task `task_name`.
  [[nodiscard]] static core::Event toEvent(std::string_view task_name, const MissRecord& record) noexcept;

 private:
  /// Move records into staged_ until it holds `limit` events.
  void drain(std::size_t limit);
  void drainTask(std::size_t i, std::size_t limit);
  /// Push staged_ into events_ (full: counted by the queue) and clear it.
  void flushStaged() noexcept;

  Executor& executor_;
  EventQueue events_;
  std::vector<core::Event> staged_;           // capacity kMaxEventsPerCycle, reserved up front
  std::vector<std::uint64_t> seen_rejected_;  // per task: miss-queue rejections already reported
  std::size_t first_task_ = 0;                // round-robin start of drain()
};

}  // namespace aerobat::middleware
