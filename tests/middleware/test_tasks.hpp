#pragma once
// Small tasks shared by the executor and monitor tests.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aerobat/core/event.hpp"
#include "aerobat/middleware/deadline_monitor.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::middleware::test {

/// Counts calls and checks the executor contract: commit(k) before step(k+1), releases on
/// the grid and increasing.
class CountingTask : public Task {
 public:
  explicit CountingTask(TaskConfig config) : Task(std::move(config)) {}

  void step(core::TimeNs t_release_ns) override {
    if (steps_.load(std::memory_order_relaxed) != commits_.load(std::memory_order_relaxed))
      ++contract_violations_;
    if (t_release_ns % config().period_ns != 0 || t_release_ns <= last_release_ns_) ++contract_violations_;
    last_release_ns_ = t_release_ns;
    steps_.fetch_add(1, std::memory_order_relaxed);
    if (throw_at_step_ != 0 && steps_.load(std::memory_order_relaxed) == throw_at_step_) {
      throw std::runtime_error(name() + " failed on purpose");
    }
  }
  void commit(core::TimeNs /*t_visible_ns*/) override { commits_.fetch_add(1, std::memory_order_relaxed); }
  void finish() override {
    finishes_.fetch_add(1, std::memory_order_relaxed);
    if (finish_log_ != nullptr) finish_log_->push_back(name());
  }

  void throwAtStep(std::uint64_t k) { throw_at_step_ = k; }
  void logFinishTo(std::vector<std::string>* log) { finish_log_ = log; }

  [[nodiscard]] std::uint64_t steps() const { return steps_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t commits() const { return commits_.load(std::memory_order_relaxed); }
  [[nodiscard]] int finishes() const { return finishes_.load(std::memory_order_relaxed); }
  [[nodiscard]] int contractViolations() const { return contract_violations_; }

 private:
  std::atomic<std::uint64_t> steps_{0};
  std::atomic<std::uint64_t> commits_{0};
  std::atomic<int> finishes_{0};
  core::TimeNs last_release_ns_ = -1;
  int contract_violations_ = 0;  // read after run() joined
  std::uint64_t throw_at_step_ = 0;
  std::vector<std::string>* finish_log_ = nullptr;
};

/// All events left in the monitor's queue (call after run() returned).
inline std::vector<core::Event> drainEvents(DeadlineMonitor& monitor) {
  std::vector<core::Event> out;
  while (auto e = monitor.events().tryPop()) out.push_back(*e);
  return out;
}

/// Events of one kind and task.
inline std::vector<core::Event> eventsOf(const std::vector<core::Event>& events, core::EventKind kind,
                                         const std::string& task) {
  std::vector<core::Event> out;
  for (const auto& e : events) {
    if (e.kind == kind && e.taskName() == task) out.push_back(e);
  }
  return out;
}

}  // namespace aerobat::middleware::test
