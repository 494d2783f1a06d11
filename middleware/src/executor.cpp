#include "aerobat/middleware/executor.hpp"

#include <algorithm>
#include <stdexcept>

#include "aerobat/core/config.hpp"

namespace aerobat::middleware {

void Executor::add(Task& task) {
  if (started_) throw std::logic_error("Executor::add('" + task.name() + "') after run() started");
  if (findStats(task.name()) != nullptr) {
    throw core::ConfigError("task '" + task.name() + "' is added twice (task names must be unique)");
  }
  slots_.push_back(std::make_unique<Slot>(task));
}

void Executor::injectOverrun(const std::string& task_name, std::uint64_t every_k, core::TimeNs extra_ns) {
  if (started_) throw std::logic_error("Executor::injectOverrun() after run() started");
  if (every_k == 0) throw core::ConfigError("inject " + task_name + ": every_k must be >= 1");
  if (extra_ns < 0) throw core::ConfigError("inject " + task_name + ": extra time must be >= 0");
  std::vector<std::string> names;
  for (auto& s : slots_) {
    if (s->task->name() == task_name) {
      s->inject_every = every_k;
      s->inject_extra_ns = extra_ns;
      return;
    }
    names.push_back(s->task->name());
  }
  throw core::ConfigError("inject: unknown task '" + task_name + "' (allowed: " + core::joinWords(names) +
                          ")");
}

void Executor::injectStall(const std::string& task_name, core::TimeNs at_ns, core::TimeNs extra_ns) {
  if (started_) throw std::logic_error("Executor::injectStall() after run() started");
  if (at_ns < 0) throw core::ConfigError("stall " + task_name + ": the time must be >= 0");
  if (extra_ns < 0) throw core::ConfigError("stall " + task_name + ": extra time must be >= 0");
  std::vector<std::string> names;
  for (auto& s : slots_) {
    if (s->task->name() == task_name) {
      auto& stalls = s->stalls;
      const auto pos = std::upper_bound(stalls.begin(), stalls.end(), at_ns,
                                        [](core::TimeNs t, const Slot::Stall& st) { return t < st.at_ns; });
      stalls.insert(pos, Slot::Stall{at_ns, extra_ns});
      return;
    }
    names.push_back(s->task->name());
  }
  throw core::ConfigError("stall: unknown task '" + task_name + "' (allowed: " + core::joinWords(names) + ")");
}

void Executor::setStartedCallback(std::function<void(const Executor&)> callback) {
  if (started_) throw std::logic_error("Executor::setStartedCallback() after run() started");
  started_callback_ = std::move(callback);
}

const TaskStats* Executor::findStats(std::string_view name) const noexcept {
  for (const auto& s : slots_) {
    if (s->task->name() == name) return &s->stats;
  }
  return nullptr;
}

std::vector<TaskStatsSnapshot> Executor::snapshots() const {
  std::vector<TaskStatsSnapshot> out;
  out.reserve(slots_.size());
  for (const auto& s : slots_) out.push_back(s->stats.snapshot());
  return out;
}

NextRelease Executor::completeCycle(Slot& s, std::uint64_t cycle, std::int64_t index, core::TimeNs t_start_ns,
                                    core::TimeNs t_end_ns, core::TimeNs exec_ns) noexcept {
  const core::TimeNs t_release_ns = s.grid.releaseNs(index);
  const core::TimeNs deadline_ns = s.task->config().deadline_ns;
  const core::TimeNs response_ns = t_end_ns - t_release_ns;
  const bool missed = response_ns > deadline_ns;
  s.stats.recordCycle(t_start_ns - t_release_ns, exec_ns, missed);
  MissRecord rec;
  rec.cycle = cycle;
  rec.t_release_ns = t_release_ns;
  rec.exec_ns = exec_ns;
  rec.response_ns = response_ns;
  rec.deadline_ns = deadline_ns;
  // A full queue counts the rejection itself (rejectedPushes); never wait for the monitor.
  if (missed) static_cast<void>(s.misses.tryPush(rec));
  const NextRelease next = s.grid.next(index, t_end_ns);
  if (next.skipped > 0) {
    s.stats.recordOverruns(next.skipped);
    rec.kind = MissRecord::Kind::kOverrun;
    rec.skipped = next.skipped;
    static_cast<void>(s.misses.tryPush(rec));
  }
  return next;
}

void Executor::beginRun() {
  if (started_) throw std::logic_error("Executor::run() may be called only once");
  started_ = true;
}

void Executor::announceStarted(std::vector<std::string> report) {
  setup_report_ = std::move(report);
  if (started_callback_) started_callback_(*this);
}

void Executor::finishAll() {
  std::exception_ptr first;
  for (auto& s : slots_) {
    if (!first && s->error) first = s->error;
  }
  for (auto& s : slots_) {
    try {
      s->task->finish();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace aerobat::middleware
