// Mailbox semantics on one thread: latest value wins, generations and missed counts.
#include "aerobat/middleware/mailbox.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <type_traits>

namespace aerobat::middleware {
namespace {

static_assert(!std::is_copy_constructible_v<Mailbox<int>>);
static_assert(!std::is_move_constructible_v<Mailbox<int>>);

TEST(Mailbox, EmptyReadsDefaultWithGenerationZero) {
  Mailbox<int> box;
  const auto r = box.read();
  EXPECT_FALSE(r.fresh);
  EXPECT_EQ(r.generation, 0U);
  EXPECT_EQ(r.missed, 0U);
  EXPECT_EQ(r.value, 0);
  EXPECT_EQ(box.peekGeneration(), 0U);
  int out = 5;
  EXPECT_FALSE(box.tryRead(out));
  EXPECT_EQ(out, 5);
}

TEST(Mailbox, InitialValueIsSeenBeforeAnyWrite) {
  Mailbox<std::string> box(std::string("hold"));
  EXPECT_EQ(box.read().value, "hold");
  box.write("one");
  EXPECT_EQ(box.read().value, "one");
}

TEST(Mailbox, ReadsLatestWriteOnce) {
  Mailbox<int> box;
  box.write(10);
  EXPECT_EQ(box.peekGeneration(), 1U);
  const auto r = box.read();
  EXPECT_TRUE(r.fresh);
  EXPECT_EQ(r.value, 10);
  EXPECT_EQ(r.generation, 1U);
  EXPECT_EQ(r.missed, 0U);
  // Nothing new: same value, not fresh.
  const auto again = box.read();
  EXPECT_FALSE(again.fresh);
  EXPECT_EQ(again.value, 10);
  EXPECT_EQ(again.generation, 1U);
}

TEST(Mailbox, CountsMissedWrites) {
  Mailbox<int> box;
  box.write(1);
  ASSERT_TRUE(box.read().fresh);
  box.write(2);
  box.write(3);
  box.write(4);
  const auto r = box.read();
  EXPECT_TRUE(r.fresh);
  EXPECT_EQ(r.value, 4);
  EXPECT_EQ(r.generation, 4U);
  EXPECT_EQ(r.missed, 2U);  // 2 and 3 were never seen
  EXPECT_EQ(box.lastReadGeneration(), 4U);
}

TEST(Mailbox, FirstReadAfterManyWritesCountsAllButLast) {
  Mailbox<int> box;
  for (int i = 1; i <= 7; ++i) box.write(i);
  const auto r = box.read();
  EXPECT_EQ(r.value, 7);
  EXPECT_EQ(r.missed, 6U);
}

TEST(Mailbox, TryReadCopiesOnlyFreshValues) {
  Mailbox<std::string> box;
  std::string out = "old";
  box.write(std::string("new"));
  EXPECT_TRUE(box.tryRead(out));
  EXPECT_EQ(out, "new");
  out = "kept";
  EXPECT_FALSE(box.tryRead(out));
  EXPECT_EQ(out, "kept");
}

TEST(Mailbox, AlternatingWritesAndReadsCycleAllSlots) {
  Mailbox<int> box;
  for (int i = 1; i <= 100; ++i) {
    box.write(i);
    const auto r = box.read();
    ASSERT_TRUE(r.fresh);
    ASSERT_EQ(r.value, i);
    ASSERT_EQ(r.generation, static_cast<std::uint64_t>(i));
    ASSERT_EQ(r.missed, 0U);
  }
}

TEST(Mailbox, SharedSnapshotsAreReleasedByTheWriter) {
  Mailbox<std::shared_ptr<const int>> box;
  std::weak_ptr<const int> first;
  {
    auto snap = std::make_shared<const int>(1);
    first = snap;
    box.write(std::move(snap));
  }
  EXPECT_FALSE(first.expired());  // held by the middle slot
  // Overwrites cycle through the three slots; after the reader dropped it and the writer
  // reused its slot, the first snapshot is gone.
  ASSERT_EQ(*box.read().value, 1);
  for (int i = 2; i <= 4; ++i) box.write(std::make_shared<const int>(i));
  ASSERT_EQ(*box.read().value, 4);
  for (int i = 5; i <= 7; ++i) box.write(std::make_shared<const int>(i));
  EXPECT_TRUE(first.expired());
}

}  // namespace
}  // namespace aerobat::middleware
