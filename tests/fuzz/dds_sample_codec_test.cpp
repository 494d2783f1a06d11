// SampleCodec, the dds_sample fuzz target's decoder (Cyclone DDS's own), and the target's seeds.
#include "dds_sample_codec.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "dds_sample_seeds.hpp"
#include "fuzz_support.hpp"

namespace aerobat::fuzz {
namespace {

const SampleCodec& codec() {
  static const SampleCodec c;
  return c;
}

TEST(DdsSampleCodec, DecodesWhatItEncodes) {
  aerobat_msg_Event e{};
  e.header = {1, 2, 3};
  e.t_run = 44;
  std::strcpy(e.kind, "collision");
  std::strcpy(e.task, "sim");
  std::strcpy(e.detail, "hit the wall at [1, 2, 1.5]");
  const std::string bytes = codec().encode(dds::TopicId::kEvents, e);
  bool called = false;
  EXPECT_TRUE(codec().decode<aerobat_msg_Event>(dds::TopicId::kEvents, bytes, [&](const aerobat_msg_Event& d) {
    called = true;
    EXPECT_EQ(d.header.seq, 3u);
    EXPECT_EQ(d.t_run, 44);
    EXPECT_STREQ(d.kind, "collision");
    EXPECT_STREQ(d.detail, "hit the wall at [1, 2, 1.5]");
  }));
  EXPECT_TRUE(called);
}

TEST(DdsSampleCodec, RefusesATruncatedPayload) {
  aerobat_msg_TaskStat stat{};
  std::strcpy(stat.name, "planning");
  aerobat_msg_TaskStats s{};
  s.tasks._length = s.tasks._maximum = 1;
  s.tasks._buffer = &stat;
  const std::string bytes = codec().encode(dds::TopicId::kTaskStats, s);
  const std::string cut = bytes.substr(0, bytes.size() - 12);
  EXPECT_FALSE(codec().decode<aerobat_msg_TaskStats>(dds::TopicId::kTaskStats, cut, [](const auto&) {}));
}

TEST(DdsSampleCodec, TheShippedSeedsAreTodaysEncoding) {
  const auto dir = sourceDir() / "tests" / "fuzz" / "corpus" / "dds_sample";
  const auto seeds = ddsSampleSeeds(codec());
  ASSERT_FALSE(seeds.empty());
  for (const auto& [name, bytes] : seeds) {
    std::ifstream f(dir / name, std::ios::binary);
    const std::string shipped((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(shipped, bytes) << name << " differs from today's encoding: rewrite the seeds with "
                              << "make_dds_sample_seeds tests/fuzz/corpus/dds_sample";
  }
}

}  // namespace
}  // namespace aerobat::fuzz
