#include "aerobat/middleware/realtime_executor.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <latch>
#include <optional>
#include <thread>

#include "aerobat/middleware/cpu_latency_request.hpp"

namespace aerobat::middleware {
namespace {

timespec toTimespec(core::TimeNs t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / core::kNsPerSec);
  ts.tv_nsec = static_cast<long>(t_ns % core::kNsPerSec);
  return ts;
}

/// Absolute sleep on CLOCK_MONOTONIC, resumed after signals.
void sleepUntilAbs(core::TimeNs t_abs_ns) noexcept {
  const timespec ts = toTimespec(t_abs_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

RealtimeExecutor::RealtimeExecutor(RealtimeExecutorOptions options)
    : options_(options), clock_(MonotonicClock::rawNs()) {}

RealtimeExecutor::~RealtimeExecutor() = default;

bool RealtimeExecutor::sleepUntil(core::TimeNs t_abs_ns) const noexcept {
  while (!stopRequested()) {
    const core::TimeNs now = MonotonicClock::rawNs();
    if (now >= t_abs_ns) return true;
    sleepUntilAbs(std::min(t_abs_ns, now + options_.stop_poll_ns));
  }
  return false;
}

void RealtimeExecutor::taskLoop(std::size_t i, core::TimeNs duration_ns) {
  Slot& s = slot(i);
  Task& task = *s.task;
  const core::TimeNs epoch_ns = clock_.epochNs();
  std::int64_t index = 0;
  std::uint64_t cycle = 0;
  while (true) {
    const core::TimeNs t_release_ns = s.grid.releaseNs(index);
    if (t_release_ns >= duration_ns) break;
    if (!sleepUntil(epoch_ns + t_release_ns)) break;
    const core::TimeNs t_start_ns = clock_.now();
    ++cycle;
    task.step(t_release_ns);
    const core::TimeNs extra_ns = takeInjectedNs(s, cycle, t_release_ns);
    if (extra_ns > 0) sleepUntilAbs(MonotonicClock::rawNs() + extra_ns);
    task.commit(clock_.now());
    const core::TimeNs t_end_ns = clock_.now();
    index = completeCycle(s, cycle, index, t_start_ns, t_end_ns, t_end_ns - t_start_ns).index;
  }
}

std::vector<std::thread> RealtimeExecutor::startThreads(core::TimeNs duration_ns, std::latch& ready,
                                                        std::latch& go) {
  auto body = [this, &ready, &go, duration_ns](std::size_t i) {
    const TaskConfig& cfg = slot(i).task->config();
    try {
      thread_setup_[i] =
          setupCurrentThread(threadNameForTask(cfg.name), options_.use_priorities ? cfg.priority : 0,
                             options_.use_affinity ? cfg.cpu : -1);
    } catch (...) {
      thread_setup_[i].text = threadNameForTask(cfg.name) + ": set-up failed (out of memory)";
    }
    ready.count_down();  // always, or run() would wait forever
    go.wait();
    try {
      taskLoop(i, duration_ns);
    } catch (...) {
      slot(i).error = std::current_exception();
      requestStop();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(taskCount());
  try {
    for (std::size_t i = 0; i < taskCount(); ++i) threads.emplace_back(body, i);
  } catch (...) {
    // Thread creation failed: release the threads already started into an immediate stop.
    abortStart(threads, go);
    throw;
  }
  return threads;
}

void RealtimeExecutor::abortStart(std::vector<std::thread>& threads, std::latch& go) {
  requestStop();
  go.count_down();
  for (auto& t : threads) t.join();
}

void RealtimeExecutor::run(core::TimeNs duration_ns) {
  beginRun();
  memory_lock_ =
      options_.lock_memory ? tryLockAllMemory() : MemoryLockResult{false, "mlockall: disabled by options"};
  thread_setup_.assign(taskCount(), ThreadSetupResult{});
  std::latch ready(static_cast<std::ptrdiff_t>(taskCount()));
  std::latch go(1);
  std::vector<std::thread> threads = startThreads(duration_ns, ready, go);
  ready.wait();

  std::optional<CpuLatencyRequest> cpu_latency;  // held until the end of the run
  try {
    std::vector<std::string> report{memory_lock_.text};
    if (options_.cpu_dma_latency_us >= 0)
      report.push_back(cpu_latency.emplace(options_.cpu_dma_latency_us).text());
    for (const auto& r : thread_setup_) report.push_back(r.text);
    announceStarted(std::move(report));
  } catch (...) {
    abortStart(threads, go);
    throw;
  }

  // Epoch slightly in the future so every thread is asleep before the first release.
  clock_.setEpochNs(MonotonicClock::rawNs() + options_.start_lead_ns);
  go.count_down();
  // Wait for the duration or a stop request; the task threads end on their own at the
  // duration (their next release would be at or after it).
  while (!stopRequested() && clock_.now() < duration_ns) {
    // now_ns is negative until the epoch: with an unbounded run (duration = max) duration - now
    // would overflow, so it is only formed within one poll interval of the end.
    const core::TimeNs now_ns = clock_.now();
    const bool near_end = now_ns >= duration_ns - options_.stop_poll_ns;
    sleepUntilAbs(clock_.epochNs() + now_ns + (near_end ? duration_ns - now_ns : options_.stop_poll_ns));
  }
  for (auto& t : threads) t.join();
  finishAll();
}

}  // namespace aerobat::middleware
