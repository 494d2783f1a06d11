// Two threads through one Mailbox: the reader never sees a torn value, generations only
// increase, and seen + missed accounts for every write.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <thread>

#include "aerobat/middleware/mailbox.hpp"
#include "stress_config.hpp"

namespace aerobat::middleware {
namespace {

using test::stressCount;

/// Every field equals the write's generation; a torn read would mix two writes.
struct Stamped {
  std::array<std::uint64_t, 16> fields{};
  [[nodiscard]] bool consistent() const {
    for (const auto f : fields) {
      if (f != fields[0]) return false;
    }
    return true;
  }
};

TEST(MailboxStress, ReaderSeesWholeValuesInIncreasingGenerations) {
  const std::uint64_t n = stressCount(5'000'000, 300'000);
  Mailbox<Stamped> box;
  std::thread writer([&] {
    Stamped s;
    for (std::uint64_t g = 1; g <= n; ++g) {
      s.fields.fill(g);
      box.write(s);
    }
  });
  std::uint64_t torn = 0;
  std::uint64_t wrong_generation = 0;
  std::uint64_t not_increasing = 0;
  std::uint64_t fresh_reads = 0;
  std::uint64_t missed_total = 0;
  std::uint64_t last = 0;
  while (last < n) {
    const auto r = box.read();
    if (!r.value.consistent()) ++torn;
    if (!r.fresh) continue;
    if (r.value.fields[0] != r.generation) ++wrong_generation;
    if (r.generation <= last) ++not_increasing;
    ++fresh_reads;
    missed_total += r.missed;
    last = r.generation;
  }
  writer.join();
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(wrong_generation, 0U);
  EXPECT_EQ(not_increasing, 0U);
  EXPECT_EQ(fresh_reads + missed_total, n);
  EXPECT_EQ(box.peekGeneration(), n);
}

TEST(MailboxStress, SharedPointerPayloadsSurviveConcurrentReplacement) {
  const std::uint64_t n = stressCount(1'000'000, 200'000);
  Mailbox<std::shared_ptr<const Stamped>> box;
  std::thread writer([&] {
    for (std::uint64_t g = 1; g <= n; ++g) {
      auto s = std::make_shared<Stamped>();
      s->fields.fill(g);
      box.write(std::shared_ptr<const Stamped>(std::move(s)));
    }
  });
  std::uint64_t bad = 0;
  std::uint64_t last = 0;
  while (last < n) {
    const auto r = box.read();
    if (!r.fresh) continue;
    if (!r.value || !r.value->consistent() || r.value->fields[0] != r.generation) ++bad;
    last = r.generation;
  }
  writer.join();
  EXPECT_EQ(bad, 0U);
}

TEST(MailboxStress, PeekGenerationFromAThirdThreadIsMonotonic) {
  const std::uint64_t n = stressCount(2'000'000, 200'000);
  Mailbox<std::uint64_t> box;
  std::thread writer([&] {
    for (std::uint64_t g = 1; g <= n; ++g) box.write(g);
  });
  std::uint64_t decreases = 0;
  std::uint64_t prev = 0;
  while (prev < n) {
    const std::uint64_t g = box.peekGeneration();
    if (g < prev) ++decreases;
    prev = g;
  }
  writer.join();
  EXPECT_EQ(decreases, 0U);
}

}  // namespace
}  // namespace aerobat::middleware
