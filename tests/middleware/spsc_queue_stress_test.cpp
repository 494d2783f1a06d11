// Two threads through one SpscQueue: every item arrives once, in order, none lost.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <thread>

#include "aerobat/middleware/spsc_queue.hpp"
#include "stress_config.hpp"

namespace aerobat::middleware {
namespace {

using test::stressCount;

TEST(SpscQueueStress, SequenceNumbersArriveInOrderWithoutLossOrDuplicates) {
  const std::uint64_t n = stressCount(10'000'000, 400'000);
  SpscQueue<std::uint64_t, 1024> q;
  std::uint64_t producer_retries = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < n; ++i) {
      while (!q.tryPush(i)) ++producer_retries;
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t out_of_order = 0;
  while (expected < n) {
    const std::uint64_t* p = q.front();
    if (p == nullptr) continue;
    if (*p != expected) ++out_of_order;
    expected = *p + 1;
    q.pop();
  }
  producer.join();
  EXPECT_EQ(out_of_order, 0U);
  EXPECT_EQ(expected, n);
  EXPECT_EQ(q.front(), nullptr);
  // Every failed attempt was counted, and only those.
  EXPECT_EQ(q.rejectedPushes(), producer_retries);
}

TEST(SpscQueueStress, TinyQueueStaysConsistent) {
  // Capacity 2 makes the queue flip between full and empty constantly.
  const std::uint64_t n = stressCount(1'000'000, 200'000);
  SpscQueue<std::uint64_t, 2> q;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < n; ++i) {
      while (!q.tryPush(i)) {
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t wrong = 0;
  while (expected < n) {
    if (auto v = q.tryPop()) {
      if (*v != expected) ++wrong;
      expected = *v + 1;
    }
  }
  producer.join();
  EXPECT_EQ(wrong, 0U);
  EXPECT_EQ(expected, n);
}

TEST(SpscQueueStress, NonTrivialElementsCrossThreadsIntact) {
  const std::uint64_t n = stressCount(1'000'000, 200'000);
  SpscQueue<std::unique_ptr<std::uint64_t>, 256> q;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < n; ++i) {
      auto item = std::make_unique<std::uint64_t>(i);
      while (!q.tryPush(std::move(item))) {
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t wrong = 0;
  while (expected < n) {
    auto v = q.tryPop();
    if (!v) continue;
    if (!*v || **v != expected) ++wrong;
    ++expected;
  }
  producer.join();
  EXPECT_EQ(wrong, 0U);
}

}  // namespace
}  // namespace aerobat::middleware
