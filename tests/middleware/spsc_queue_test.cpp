// SpscQueue semantics on one thread: full, empty, wrap-around, rejected pushes, element
// lifetime for non-trivial types.
#include "aerobat/middleware/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <type_traits>

namespace aerobat::middleware {
namespace {

static_assert(!std::is_copy_constructible_v<SpscQueue<int, 4>>);
static_assert(!std::is_move_constructible_v<SpscQueue<int, 4>>);
static_assert(!std::is_copy_assignable_v<SpscQueue<int, 4>>);
static_assert(SpscQueue<int, 8>::capacity() == 8);

/// Counts live instances to check construction/destruction balance.
struct Tracked {
  static inline int live = 0;
  int value = 0;
  explicit Tracked(int v) : value(v) { ++live; }
  Tracked(const Tracked& o) : value(o.value) { ++live; }
  Tracked(Tracked&& o) noexcept : value(o.value) { ++live; }
  Tracked& operator=(const Tracked&) = default;
  ~Tracked() { --live; }
};

TEST(SpscQueue, StartsEmpty) {
  SpscQueue<int, 4> q;
  EXPECT_EQ(q.front(), nullptr);
  EXPECT_FALSE(q.tryPop().has_value());
  EXPECT_EQ(q.sizeApprox(), 0U);
  EXPECT_TRUE(q.emptyApprox());
  EXPECT_EQ(q.rejectedPushes(), 0U);
}

TEST(SpscQueue, FifoOrder) {
  SpscQueue<int, 8> q;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(q.tryPush(i));
  EXPECT_EQ(q.sizeApprox(), 5U);
  for (int i = 0; i < 5; ++i) {
    const auto v = q.tryPop();
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(*v, i);
  }
  EXPECT_FALSE(q.tryPop().has_value());
}

TEST(SpscQueue, FullRejectsAndCounts) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(q.tryPush(i));
  EXPECT_EQ(q.sizeApprox(), 4U);
  EXPECT_FALSE(q.tryPush(99));
  EXPECT_FALSE(q.tryEmplace(98));
  EXPECT_EQ(q.rejectedPushes(), 2U);
  // The rejected items did not replace anything.
  EXPECT_EQ(*q.front(), 0);
  q.pop();
  EXPECT_TRUE(q.tryPush(4));
  EXPECT_EQ(q.rejectedPushes(), 2U);
  for (int i = 1; i <= 4; ++i) EXPECT_EQ(q.tryPop().value(), i);
}

TEST(SpscQueue, WrapsAroundManyTimes) {
  SpscQueue<int, 4> q;
  int next_in = 0;
  int next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int burst = 1 + round % 4;
    for (int k = 0; k < burst; ++k) ASSERT_TRUE(q.tryPush(next_in++));
    for (int k = 0; k < burst; ++k) {
      int* p = q.front();
      ASSERT_NE(p, nullptr);
      EXPECT_EQ(*p, next_out++);
      q.pop();
    }
  }
  EXPECT_EQ(q.front(), nullptr);
  EXPECT_EQ(q.rejectedPushes(), 0U);
}

TEST(SpscQueue, FrontPeeksWithoutRemoving) {
  SpscQueue<std::string, 2> q;
  ASSERT_TRUE(q.tryEmplace(3, 'x'));
  ASSERT_NE(q.front(), nullptr);
  EXPECT_EQ(*q.front(), "xxx");
  EXPECT_EQ(*q.front(), "xxx");
  EXPECT_EQ(q.sizeApprox(), 1U);
  q.pop();
  EXPECT_EQ(q.front(), nullptr);
}

TEST(SpscQueue, MoveOnlyElements) {
  SpscQueue<std::unique_ptr<int>, 4> q;
  auto p = std::make_unique<int>(7);
  ASSERT_TRUE(q.tryPush(std::move(p)));
  EXPECT_EQ(p, nullptr);
  auto out = q.tryPop();
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(**out, 7);
}

TEST(SpscQueue, RejectedMoveLeavesValue) {
  SpscQueue<std::unique_ptr<int>, 2> q;
  ASSERT_TRUE(q.tryPush(std::make_unique<int>(1)));
  ASSERT_TRUE(q.tryPush(std::make_unique<int>(2)));
  auto p = std::make_unique<int>(3);
  EXPECT_FALSE(q.tryPush(std::move(p)));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 3);
}

TEST(SpscQueue, DestroysElementsOnPopAndDestruction) {
  Tracked::live = 0;
  {
    SpscQueue<Tracked, 8> q;
    for (int i = 0; i < 6; ++i) ASSERT_TRUE(q.tryEmplace(i));
    EXPECT_EQ(Tracked::live, 6);
    q.pop();
    EXPECT_EQ(Tracked::live, 5);
    {
      auto v = q.tryPop();
      ASSERT_TRUE(v.has_value());
      EXPECT_EQ(v->value, 1);
      EXPECT_EQ(Tracked::live, 5);  // 4 queued + the one moved out
    }
    EXPECT_EQ(Tracked::live, 4);
  }
  EXPECT_EQ(Tracked::live, 0);  // the destructor destroyed the 4 left
}

TEST(SpscQueue, SharedPtrReferencesReleased) {
  auto payload = std::make_shared<const int>(42);
  {
    SpscQueue<std::shared_ptr<const int>, 4> q;
    ASSERT_TRUE(q.tryPush(payload));
    ASSERT_TRUE(q.tryPush(payload));
    EXPECT_EQ(payload.use_count(), 3);
    q.pop();
    EXPECT_EQ(payload.use_count(), 2);
  }
  EXPECT_EQ(payload.use_count(), 1);
}

TEST(SpscQueue, OverAlignedElements) {
  struct alignas(128) Big {
    int v = 0;
  };
  SpscQueue<Big, 4> q;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(q.tryPush(Big{i}));
  for (int i = 0; i < 4; ++i) {
    Big* p = q.front();
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 128, 0U);
    EXPECT_EQ(p->v, i);
    q.pop();
  }
}

}  // namespace
}  // namespace aerobat::middleware
