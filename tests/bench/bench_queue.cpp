// SpscQueue against boost::lockfree::spsc_queue and moodycamel::ReaderWriterQueue, same
// binary, same element type (int64) and capacity (1024):
//  - Throughput: a producer pinned to CPU 0 and a consumer pinned to CPU 1 move 1 Mi items
//    per iteration; items/s is the figure.
//  - RoundTrip: ping-pong over two queues (CPU 0 -> CPU 1 -> CPU 0); time per iteration is
//    one round trip (two hand-offs).
// Pinning is reported in the label ("pinned" or "unpinned"). Both threads also ask for
// SCHED_FIFO 10 (granted to root): on a shared 2-core machine a spinning benchmark thread that
// loses its CPU to a compile job turns a sub-microsecond round trip into a scheduler time
// slice (docs/benchmarks.md, runtime primitives), so without it the figures measure the load,
// not the queues ("fifo" in the label when granted).
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <readerwriterqueue/readerwriterqueue.h>
#include <algorithm>
#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "aerobat/middleware/spsc_queue.hpp"

namespace {

constexpr std::size_t kCapacity = 1024;
constexpr std::int64_t kItemsPerIteration = 1 << 20;
constexpr std::int64_t kStop = -1;

std::atomic<int> g_fifo_refused{0};

bool pinTo(int cpu) {
  sched_param param{};
  param.sched_priority = 10;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) g_fifo_refused.store(1);
  if (std::thread::hardware_concurrency() < 2) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

/// The benchmark's own thread back to normal scheduling on every CPU; the label's suffix.
std::string unpinMain(bool pinned) {
  sched_param param{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  cpu_set_t set;
  CPU_ZERO(&set);
  for (unsigned c = 0; c < std::thread::hardware_concurrency(); ++c) CPU_SET(c, &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  return std::string(pinned ? " pinned" : " unpinned") + (g_fifo_refused.load() ? "" : " fifo");
}

struct AerobatQueue {
  static constexpr const char* kName = "aerobat::SpscQueue";
  aerobat::middleware::SpscQueue<std::int64_t, kCapacity> q;
  bool push(std::int64_t v) noexcept { return q.tryPush(v); }
  bool pop(std::int64_t& v) noexcept {
    const std::int64_t* p = q.front();
    if (p == nullptr) return false;
    v = *p;
    q.pop();
    return true;
  }
};

struct BoostQueue {
  static constexpr const char* kName = "boost::lockfree::spsc_queue";
  boost::lockfree::spsc_queue<std::int64_t, boost::lockfree::capacity<kCapacity>> q;
  bool push(std::int64_t v) noexcept { return q.push(v); }
  bool pop(std::int64_t& v) noexcept { return q.pop(v); }
};

struct MoodycamelQueue {
  static constexpr const char* kName = "moodycamel::ReaderWriterQueue";
  moodycamel::ReaderWriterQueue<std::int64_t> q{kCapacity};
  bool push(std::int64_t v) noexcept { return q.try_enqueue(v); }  // never allocates
  bool pop(std::int64_t& v) noexcept { return q.try_dequeue(v); }
};

/// State shared by the two benchmark threads, each field on its own cache line so that the
/// harness itself adds no false sharing (the queues are what is measured).
struct alignas(64) SharedCounter {
  std::atomic<std::int64_t> value{0};
};

template <typename Q>
void BM_Throughput(benchmark::State& state) {
  const auto q = std::make_unique<Q>();
  const auto consumed = std::make_unique<SharedCounter>();
  const auto disorder = std::make_unique<SharedCounter>();
  const auto consumer_pinned = std::make_unique<SharedCounter>();
  // Raw pointers by value: the consumer never reads the producer's stack.
  std::thread consumer(
      [queue = q.get(), done = consumed.get(), bad = disorder.get(), pin = consumer_pinned.get()] {
        pin->value.store(pinTo(1) ? 1 : 0);
        std::int64_t expected = 0;
        std::int64_t v = 0;
        while (true) {
          if (!queue->pop(v)) continue;
          if (v == kStop) break;
          if (v != expected) bad->value.store(1, std::memory_order_relaxed);
          ++expected;
          if (expected % kItemsPerIteration == 0) done->value.store(expected, std::memory_order_release);
        }
      });
  const bool producer_pinned = pinTo(0);
  Q* const queue = q.get();
  std::int64_t next = 0;
  for (auto _ : state) {
    const std::int64_t end = next + kItemsPerIteration;
    for (; next < end; ++next) {
      while (!queue->push(next)) {
      }
    }
    while (consumed->value.load(std::memory_order_acquire) != end) {
    }
  }
  while (!queue->push(kStop)) {
  }
  consumer.join();
  if (disorder->value.load() != 0) state.SkipWithError("items arrived out of order");
  state.SetItemsProcessed(state.iterations() * kItemsPerIteration);
  const bool pinned = producer_pinned && consumer_pinned->value.load() == 1;
  state.SetLabel(std::string(Q::kName) + unpinMain(pinned));
}

template <typename Q>
void BM_RoundTrip(benchmark::State& state) {
  const auto ping = std::make_unique<Q>();
  const auto pong = std::make_unique<Q>();
  const auto echo_pinned = std::make_unique<SharedCounter>();
  std::thread echo([in = ping.get(), out = pong.get(), pin = echo_pinned.get()] {
    pin->value.store(pinTo(1) ? 1 : 0);
    std::int64_t v = 0;
    while (true) {
      if (!in->pop(v)) continue;
      if (v == kStop) break;
      while (!out->push(v)) {
      }
    }
  });
  const bool pinned = pinTo(0);
  Q* const out = ping.get();
  Q* const in = pong.get();
  std::int64_t i = 0;
  std::int64_t v = 0;
  for (auto _ : state) {
    while (!out->push(i)) {
    }
    while (!in->pop(v)) {
    }
    benchmark::DoNotOptimize(v);
    ++i;
  }
  while (!out->push(kStop)) {
  }
  echo.join();
  if (v != i - 1) state.SkipWithError("wrong echo");
  state.SetLabel(std::string(Q::kName) + unpinMain(pinned && echo_pinned->value.load() == 1));
}

// Many short repetitions, run in random interleaved order (see main): the noise of a shared
// machine changes over seconds, and back-to-back repetitions would hand it to one queue.
// Compare the medians.
#define AEROBAT_QUEUE_BENCH(fn, Q) \
  BENCHMARK_TEMPLATE(fn, Q)->UseRealTime()->MinTime(0.2)->Repetitions(12)->DisplayAggregatesOnly(true)
AEROBAT_QUEUE_BENCH(BM_Throughput, AerobatQueue)->Unit(benchmark::kMillisecond);
AEROBAT_QUEUE_BENCH(BM_Throughput, BoostQueue)->Unit(benchmark::kMillisecond);
AEROBAT_QUEUE_BENCH(BM_Throughput, MoodycamelQueue)->Unit(benchmark::kMillisecond);
AEROBAT_QUEUE_BENCH(BM_RoundTrip, AerobatQueue)->Unit(benchmark::kNanosecond);
AEROBAT_QUEUE_BENCH(BM_RoundTrip, BoostQueue)->Unit(benchmark::kNanosecond);
AEROBAT_QUEUE_BENCH(BM_RoundTrip, MoodycamelQueue)->Unit(benchmark::kNanosecond);

}  // namespace

int main(int argc, char** argv) {
  // Random interleaving on unless the command line says otherwise.
  std::vector<char*> args(argv, argv + argc);
  std::string interleave = "--benchmark_enable_random_interleaving=true";
  const bool given = std::any_of(args.begin(), args.end(), [](const char* a) {
    return std::string_view(a).starts_with("--benchmark_enable_random_interleaving");
  });
  if (!given) args.insert(args.begin() + 1, interleave.data());
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
