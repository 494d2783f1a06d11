// McapWriter against the hand-written structural reader (mcap_structure.hpp): layout, indexes,
// CRCs and statistics for each compression; chunking; metadata; errors.
#include "aerobat/mcap/mcap_writer.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <system_error>

#include "mcap_structure.hpp"
#include "temp_dir.hpp"

namespace aerobat::mcap {
namespace {

namespace fs = std::filesystem;

using test::tempFile;

std::string poseJson(std::uint32_t seq) {
  return R"({"timestamp":{"sec":)" + std::to_string(seq / 100) + R"(,"nsec":0},"frame_id":"world",)" +
         R"("pose":{"position":{"x":)" + std::to_string(seq) + R"(,"y":0,"z":1.5},)" +
         R"("orientation":{"x":0,"y":0,"z":0,"w":1}}})";
}

class McapWriterCompression : public ::testing::TestWithParam<Compression> {};

TEST_P(McapWriterCompression, WritesAFileWhoseIndexesStatisticsAndCrcsAllAgree) {
  const fs::path path = tempFile("all_" + std::string(compressionName(GetParam())) + ".mcap");
  std::vector<test::TestMessage> written;
  {
    McapWriterOptions options;
    options.profile = "x-aerobat";
    options.compression = GetParam();
    options.chunk_size_bytes = 4096;
    McapWriter writer(path, options);
    const std::uint16_t pose = writer.addSchema("foxglove.PoseInFrame", "jsonschema", R"({"type":"object"})");
    const std::uint16_t log = writer.addSchema("foxglove.Log", "jsonschema", R"({"type":"object"})");
    const std::uint16_t c_pose = writer.addChannel("/pose", "json", pose, {{"frame", "world"}});
    const std::uint16_t c_log = writer.addChannel("/log", "json", log);
    const std::uint16_t c_raw = writer.addChannel("/raw", "json", 0);
    EXPECT_EQ(writer.addMetadata("run", {{"mission", "default"}, {"seed", "1"}}), WriteStatus::kOk);
    for (std::uint32_t i = 0; i < 600; ++i) {
      const std::uint16_t ch = i % 6 == 0 ? c_log : (i % 6 == 1 ? c_raw : c_pose);
      const std::string data = poseJson(i);
      const std::uint64_t t = 1'000'000'000ull + i * 1'000'000ull;
      ASSERT_EQ(writer.write(ch, i, t, t - 500, data), WriteStatus::kOk);
      written.push_back(test::TestMessage{ch, i, t, t - 500, data});
    }
    EXPECT_GT(writer.chunkCount(), 5u);
    ASSERT_EQ(writer.close(), WriteStatus::kOk);
    EXPECT_EQ(writer.messageCount(), 600u);
    EXPECT_EQ(writer.bytesWritten(), fs::file_size(path));
  }
  const std::vector<std::uint8_t> file = test::readFile(path.string());
  const test::SummaryView view = test::checkStructure(file);
  EXPECT_EQ(view.schemas,
            (std::map<std::uint16_t, std::string>{{1, "foxglove.PoseInFrame"}, {2, "foxglove.Log"}}));
  EXPECT_EQ(view.channels, (std::map<std::uint16_t, std::string>{{1, "/pose"}, {2, "/log"}, {3, "/raw"}}));
  EXPECT_EQ(view.message_count, 600u);
  EXPECT_EQ(view.channel_counts, (std::map<std::uint16_t, std::uint64_t>{{1, 400}, {2, 100}, {3, 100}}));
  EXPECT_EQ(view.start, 1'000'000'000ull);
  EXPECT_EQ(view.end, 1'000'000'000ull + 599 * 1'000'000ull);
  EXPECT_EQ(view.metadata_count, 1u);
  EXPECT_EQ(view.metadata_names, std::vector<std::string>{"run"});
  // JSON text compresses: with a compressor every chunk uses it.
  for (const std::string& c : view.chunk_compressions) EXPECT_EQ(c, compressionName(GetParam()));

  // A streaming read sees every message, in order, bit for bit, and then the footer.
  const test::StreamRead stream = test::streamRead(file);
  EXPECT_TRUE(stream.reached_footer);
  ASSERT_EQ(stream.messages.size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_EQ(stream.messages[i].channel_id, written[i].channel_id);
    EXPECT_EQ(stream.messages[i].sequence, written[i].sequence);
    EXPECT_EQ(stream.messages[i].log_time, written[i].log_time);
    EXPECT_EQ(stream.messages[i].publish_time, written[i].publish_time);
    EXPECT_EQ(stream.messages[i].data, written[i].data);
  }
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapWriterCompression,
                         ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const auto& info) {
                           return std::string(info.param == Compression::kNone ? "none"
                                                                               : compressionName(info.param));
                         });

TEST(McapWriter, StartsANewChunkOnceTheThresholdIsReachedAndOnFlush) {
  const fs::path path = tempFile("threshold.mcap");
  McapWriterOptions options;
  options.compression = Compression::kNone;
  options.chunk_size_bytes = 1000;
  McapWriter writer(path, options);
  const std::uint16_t ch = writer.addChannel("/a", "json", 0);
  const std::string data(77, 'x');  // a 108-byte Message record
  for (std::uint32_t i = 0; i < 9; ++i) ASSERT_EQ(writer.write(ch, i, i, i, data), WriteStatus::kOk);
  EXPECT_EQ(writer.chunkCount(), 0u);
  EXPECT_EQ(writer.bufferedBytes(), 9u * 108u);
  ASSERT_EQ(writer.write(ch, 9, 9, 9, data), WriteStatus::kOk);  // 1080 >= 1000: written
  EXPECT_EQ(writer.chunkCount(), 1u);
  EXPECT_EQ(writer.bufferedBytes(), 0u);
  ASSERT_EQ(writer.write(ch, 10, 10, 10, data), WriteStatus::kOk);
  ASSERT_EQ(writer.flushChunk(), WriteStatus::kOk);
  ASSERT_EQ(writer.flushChunk(), WriteStatus::kOk);  // empty: no chunk
  EXPECT_EQ(writer.chunkCount(), 2u);
  ASSERT_EQ(writer.close(), WriteStatus::kOk);
  const test::SummaryView view = test::checkStructure(test::readFile(path.string()));
  EXPECT_EQ(view.chunk_count, 2u);
  EXPECT_EQ(view.message_count, 11u);
}

TEST(McapWriter, StoresAnIncompressibleChunkUncompressed) {
  const fs::path path = tempFile("random.mcap");
  McapWriter writer(path);  // zstd by default
  const std::uint16_t ch = writer.addChannel("/noise", "x-bytes", 0);
  std::mt19937 rng(7);
  std::vector<std::uint8_t> noise(64 * 1024);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  ASSERT_EQ(writer.write(ch, 0, 1, 1, noise), WriteStatus::kOk);
  ASSERT_EQ(writer.flushChunk(), WriteStatus::kOk);
  ASSERT_EQ(writer.write(ch, 1, 2, 2, std::string(64 * 1024, 'a')), WriteStatus::kOk);
  ASSERT_EQ(writer.close(), WriteStatus::kOk);
  const std::vector<std::uint8_t> file = test::readFile(path.string());
  const test::SummaryView view = test::checkStructure(file);
  EXPECT_EQ(view.chunk_compressions, (std::vector<std::string>{"", "zstd"}));
  const test::StreamRead stream = test::streamRead(file);
  ASSERT_EQ(stream.messages.size(), 2u);
  EXPECT_EQ(stream.messages[0].data, std::string(noise.begin(), noise.end()));
}

TEST(McapWriter, IndexesMessagesWrittenOutOfOrderByLogTime) {
  const fs::path path = tempFile("unordered.mcap");
  McapWriter writer(path);
  const std::uint16_t a = writer.addChannel("/a", "json", 0);
  const std::uint16_t b = writer.addChannel("/b", "json", 0);
  for (std::uint64_t t : {50u, 10u, 30u, 20u, 40u}) {
    ASSERT_EQ(writer.write(t % 20 == 0 ? a : b, 0, t, t, "{}"), WriteStatus::kOk);
  }
  ASSERT_EQ(writer.close(), WriteStatus::kOk);
  // checkStructure asserts each message index is in log-time order and points at its message.
  const test::SummaryView view = test::checkStructure(test::readFile(path.string()));
  EXPECT_EQ(view.start, 10u);
  EXPECT_EQ(view.end, 50u);
}

TEST(McapWriter, AFileWithNoChannelsIsStillComplete) {
  const fs::path path = tempFile("empty.mcap");
  McapWriter writer(path);
  ASSERT_EQ(writer.close(), WriteStatus::kOk);
  ASSERT_EQ(writer.close(), WriteStatus::kOk);  // idempotent
  const test::SummaryView view = test::checkStructure(test::readFile(path.string()));
  EXPECT_EQ(view.message_count, 0u);
  EXPECT_EQ(view.chunk_count, 0u);
}

TEST(McapWriter, RefusesAMessageOnAnUnknownChannelAndWritesNothing) {
  const fs::path path = tempFile("unknown.mcap");
  McapWriter writer(path);
  const std::uint16_t ch = writer.addChannel("/a", "json", 0);
  EXPECT_EQ(writer.write(0, 0, 1, 1, "{}"), WriteStatus::kUnknownChannel);
  EXPECT_EQ(writer.write(ch + 1, 0, 1, 1, "{}"), WriteStatus::kUnknownChannel);
  EXPECT_EQ(writer.messageCount(), 0u);
  EXPECT_EQ(writer.bufferedBytes(), 0u);
  EXPECT_THROW((void)writer.addChannel("/b", "json", 5), std::logic_error);
  ASSERT_EQ(writer.close(), WriteStatus::kOk);
  EXPECT_EQ(writer.write(ch, 0, 1, 1, "{}"), WriteStatus::kClosed);
  EXPECT_THROW((void)writer.addSchema("s", "jsonschema", "{}"), std::logic_error);
}

TEST(McapWriter, ThrowsAtOpenNamingThePathItCannotCreate) {
  try {
    McapWriter writer("/nonexistent_dir_for_aerobat/flight.mcap");
    FAIL() << "no exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_for_aerobat/flight.mcap"), std::string::npos);
    EXPECT_EQ(e.code().value(), ENOENT);
  }
}

TEST(McapWriter, LatchesTheFirstIoErrorAndReportsItFromEveryLaterCall) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  struct sigaction previous {};
  ASSERT_EQ(::sigaction(SIGPIPE, &ignore, &previous), 0);
  {
    McapWriter writer(fds[1], /*owns_fd=*/true);  // the header fits in the pipe's buffer
    const std::uint16_t ch = writer.addChannel("/a", "json", 0);
    ::close(fds[0]);  // the reader is gone: the next write(2) fails with EPIPE
    ASSERT_EQ(writer.write(ch, 0, 1, 1, "{}"), WriteStatus::kOk);  // buffered only
    EXPECT_EQ(writer.flushChunk(), WriteStatus::kIoError);
    EXPECT_NE(writer.error().find("Broken pipe"), std::string::npos) << writer.error();
    EXPECT_EQ(writer.write(ch, 1, 2, 2, "{}"), WriteStatus::kIoError);
    EXPECT_EQ(writer.addMetadata("m", {}), WriteStatus::kIoError);
    EXPECT_EQ(writer.close(), WriteStatus::kIoError);
    EXPECT_EQ(writer.close(), WriteStatus::kIoError);
  }
  ASSERT_EQ(::sigaction(SIGPIPE, &previous, nullptr), 0);
}

}  // namespace
}  // namespace aerobat::mcap
