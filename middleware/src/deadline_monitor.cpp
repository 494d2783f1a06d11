#include "aerobat/middleware/deadline_monitor.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace aerobat::middleware {
TaskConfig DeadlineMonitor::defaultConfig() {
  return TaskConfig::make("monitor", 10.0, 100.0);
}

DeadlineMonitor::DeadlineMonitor(Executor& executor, TaskConfig config)
    : Task(std::move(config)), executor_(executor) {
  staged_.reserve(kMaxEventsPerCycle);
}

core::Event DeadlineMonitor::toEvent(std::string_view task_name, const MissRecord& record) noexcept {
  core::Event e;
  e.t_ns = record.t_release_ns;
  e.setTask(task_name);
  e.cycle = record.cycle;
  e.exec_ns = record.exec_ns;
  e.deadline_ns = record.deadline_ns;
  char detail[core::Event::kDetailLen];
  if (record.kind == MissRecord::Kind::kDeadlineMiss) {
    e.kind = core::EventKind::kDeadlineMiss;
    e.value = core::nsToMs(record.response_ns - record.deadline_ns);
    std::snprintf(detail, sizeof(detail), "ended %.3f ms after release, deadline %.3f ms (late %.3f ms)",
                  core::nsToMs(record.response_ns), core::nsToMs(record.deadline_ns), e.value);
  } else {
    e.kind = core::EventKind::kOverrun;
    e.value = static_cast<double>(record.skipped);
    std::snprintf(detail, sizeof(detail), "ended %.3f ms after release, skipped %llu release(s)",
                  core::nsToMs(record.response_ns), static_cast<unsigned long long>(record.skipped));
  }
  e.setDetail(detail);
  return e;
}

void DeadlineMonitor::drain(std::size_t limit) {
  const std::size_t n = executor_.taskCount();
  if (seen_rejected_.size() != n) seen_rejected_.resize(n, 0);  // once: tasks are fixed after run()
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (first_task_ + k) % n;
    drainTask(i, limit);
    if (staged_.size() >= limit) {
      // Resume after this task next time, so one flooding task cannot starve the others.
      first_task_ = (i + 1) % n;
      return;
    }
  }
}

void DeadlineMonitor::drainTask(std::size_t i, std::size_t limit) {
  Executor::MissQueue& q = executor_.missQueue(i);
  const std::string& name = executor_.task(i).name();
  const std::uint64_t rejected = q.rejectedPushes();
  if (rejected != seen_rejected_[i] && staged_.size() < limit) {
    core::Event e;
    e.kind = core::EventKind::kQueueFull;
    e.t_ns = executor_.clock().now();
    e.setTask(name);
    e.value = static_cast<double>(rejected - seen_rejected_[i]);
    e.setDetail("miss records lost: the monitor's input queue was full");
    staged_.push_back(e);
    seen_rejected_[i] = rejected;
  }
  while (staged_.size() < limit) {
    const MissRecord* r = q.front();
    if (r == nullptr) break;
    staged_.push_back(toEvent(name, *r));
    q.pop();
  }
}

void DeadlineMonitor::flushStaged() noexcept {
  for (const core::Event& e : staged_) static_cast<void>(events_.tryPush(e));  // full: counted
  staged_.clear();
}

void DeadlineMonitor::step(core::TimeNs /*t_release_ns*/) {
  drain(kMaxEventsPerCycle);
}

void DeadlineMonitor::commit(core::TimeNs /*t_visible_ns*/) {
  flushStaged();
}

void DeadlineMonitor::finish() {
  flushStaged();
  // No producer is left: drain until a round comes back short of a full staging buffer.
  bool more = true;
  while (more) {
    drain(kMaxEventsPerCycle);
    more = staged_.size() == kMaxEventsPerCycle;
    flushStaged();
  }
}

std::uint64_t DeadlineMonitor::missRecordsDropped() const {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < executor_.taskCount(); ++i) total += executor_.missQueue(i).rejectedPushes();
  return total;
}

std::string DeadlineMonitor::tasksJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const TaskStatsSnapshot& s : executor_.snapshots()) j[s.name] = nlohmann::ordered_json::parse(toJson(s));
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace aerobat::middleware
