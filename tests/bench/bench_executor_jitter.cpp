// Release jitter of the RealtimeExecutor (start of step - scheduled release) for one empty
// task at 100 Hz and 1 kHz, 10 s each (AEROBAT_JITTER_SECONDS overrides). The task asks for
// SCHED_FIFO 80 (AEROBAT_JITTER_PRIORITY overrides; 0 = default policy) like
// `cyclictest -p 80`; the counters say whether it was granted. jitter_vs_cyclictest.sh puts
// these figures next to cyclictest's.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "aerobat/middleware/realtime_executor.hpp"

namespace {

using aerobat::core::TimeNs;
using namespace aerobat::middleware;

class EmptyTask final : public Task {
 public:
  using Task::Task;
  void step(TimeNs /*t_release_ns*/) override {}
};

double envNumber(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atof(v) : fallback;
}

void BM_ExecutorJitter(benchmark::State& state) {
  const double period_us = static_cast<double>(state.range(0));
  const double seconds = envNumber("AEROBAT_JITTER_SECONDS", 10.0);
  const int priority = static_cast<int>(envNumber("AEROBAT_JITTER_PRIORITY", 80.0));
  for (auto _ : state) {
    RealtimeExecutor exec;
    EmptyTask task(TaskConfig::make("jitter", 1e6 / period_us, period_us * 1e-3, priority, -1));
    exec.add(task);
    exec.run(aerobat::core::secondsToNs(seconds));
    const TaskStats& s = exec.stats(0);
    const auto us = [](TimeNs ns) { return aerobat::core::nsToUs(ns); };
    state.counters["p50_us"] = us(s.jitter().percentileNs(0.50));
    state.counters["p99_us"] = us(s.jitter().percentileNs(0.99));
    state.counters["max_us"] = us(s.jitter().maxNs());
    state.counters["cycles"] = static_cast<double>(s.cycles());
    state.counters["overruns"] = static_cast<double>(s.overruns());
    state.counters["fifo"] = exec.threadSetup().at(0).fifo_ok ? 1.0 : 0.0;
    state.counters["mlock"] = exec.memoryLock().ok ? 1.0 : 0.0;
    std::string label;
    for (const std::string& line : exec.setupReport()) label += (label.empty() ? "" : "; ") + line;
    state.SetLabel(label);
  }
}

BENCHMARK(BM_ExecutorJitter)
    ->ArgName("period_us")
    ->Arg(10000)
    ->Arg(1000)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
