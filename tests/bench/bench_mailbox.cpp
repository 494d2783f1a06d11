// Mailbox write and read cost, uncontended (one thread) and contended (the other side
// running flat out on CPU 1 while CPU 0 measures), for a 128-byte state struct and for a
// shared_ptr<const> snapshot handle.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <array>
#include <atomic>
#include <memory>
#include <thread>

#include "aerobat/middleware/mailbox.hpp"

namespace {

using aerobat::middleware::Mailbox;

bool pinTo(int cpu) {
  if (std::thread::hardware_concurrency() < 2) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

struct State128 {
  std::array<double, 16> x{};
};
using Snapshot = std::shared_ptr<const State128>;

template <typename T>
T makeValue() {
  if constexpr (std::is_same_v<T, Snapshot>) {
    return std::make_shared<const State128>();
  } else {
    return T{};
  }
}

template <typename T>
void BM_MailboxWrite(benchmark::State& state) {
  pinTo(0);
  auto box = std::make_unique<Mailbox<T>>();
  const T v = makeValue<T>();
  for (auto _ : state) {
    box->write(v);
    benchmark::ClobberMemory();
  }
}

template <typename T>
void BM_MailboxReadNothingNew(benchmark::State& state) {
  pinTo(0);
  auto box = std::make_unique<Mailbox<T>>();
  box->write(makeValue<T>());
  static_cast<void>(box->read());
  for (auto _ : state) {
    const auto r = box->read();
    benchmark::DoNotOptimize(&r.value);
  }
}

template <typename T>
void BM_MailboxWriteThenRead(benchmark::State& state) {
  pinTo(0);
  auto box = std::make_unique<Mailbox<T>>();
  const T v = makeValue<T>();
  for (auto _ : state) {
    box->write(v);
    const auto r = box->read();
    benchmark::DoNotOptimize(&r.value);
  }
}

/// read() on CPU 0 while a writer on CPU 1 writes continuously.
template <typename T>
void BM_MailboxReadContended(benchmark::State& state) {
  auto box = std::make_unique<Mailbox<T>>();
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    pinTo(1);
    const T v = makeValue<T>();
    while (!stop.load(std::memory_order_relaxed)) box->write(v);
  });
  pinTo(0);
  std::uint64_t fresh = 0;
  for (auto _ : state) {
    const auto r = box->read();
    fresh += r.fresh ? 1 : 0;
    benchmark::DoNotOptimize(&r.value);
  }
  stop.store(true);
  writer.join();
  state.counters["fresh_fraction"] = static_cast<double>(fresh) / static_cast<double>(state.iterations());
}

/// write() on CPU 0 while a reader on CPU 1 reads continuously.
template <typename T>
void BM_MailboxWriteContended(benchmark::State& state) {
  auto box = std::make_unique<Mailbox<T>>();
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    pinTo(1);
    while (!stop.load(std::memory_order_relaxed)) {
      const auto r = box->read();
      benchmark::DoNotOptimize(&r.value);
    }
  });
  pinTo(0);
  const T v = makeValue<T>();
  for (auto _ : state) {
    box->write(v);
    benchmark::ClobberMemory();
  }
  stop.store(true);
  reader.join();
}

#define AEROBAT_MAILBOX_BENCH(fn)                  \
  BENCHMARK_TEMPLATE(fn, State128)->UseRealTime(); \
  BENCHMARK_TEMPLATE(fn, Snapshot)->UseRealTime()
AEROBAT_MAILBOX_BENCH(BM_MailboxWrite);
AEROBAT_MAILBOX_BENCH(BM_MailboxReadNothingNew);
AEROBAT_MAILBOX_BENCH(BM_MailboxWriteThenRead);
AEROBAT_MAILBOX_BENCH(BM_MailboxReadContended);
AEROBAT_MAILBOX_BENCH(BM_MailboxWriteContended);

}  // namespace

BENCHMARK_MAIN();
