// Crash safety of McapWriter: a file cut anywhere (or left by a SIGKILLed process) streams every
// message of every chunk written before the cut, and names its channels.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "aerobat/mcap/mcap_writer.hpp"
#include "mcap_test_reader.hpp"
#include "temp_dir.hpp"

namespace aerobat::mcap {
namespace {

namespace fs = std::filesystem;

using test::tempFile;

std::string payload(std::uint32_t seq) {
  return R"({"seq":)" + std::to_string(seq) + R"(,"pad":"abcdefgh"})";
}

/// Writes `chunks` chunks of `per_chunk` messages with explicit flushes; returns the file size
/// after each chunk (its message indexes included). The writer is closed at the end.
std::vector<std::uint64_t> writeChunks(const fs::path& path, Compression compression, int chunks,
                                       int per_chunk) {
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = std::size_t{1} << 30;  // flushChunk() only
  McapWriter writer(path, options);
  const std::uint16_t schema = writer.addSchema("s", "jsonschema", R"({"type":"object"})");
  const std::uint16_t a = writer.addChannel("/a", "json", schema);
  const std::uint16_t b = writer.addChannel("/b", "json", 0);
  std::vector<std::uint64_t> boundaries{writer.bytesWritten()};
  std::uint32_t seq = 0;
  for (int c = 0; c < chunks; ++c) {
    for (int i = 0; i < per_chunk; ++i, ++seq) {
      EXPECT_EQ(writer.write(seq % 3 == 0 ? b : a, seq, seq, seq, payload(seq)), WriteStatus::kOk);
    }
    EXPECT_EQ(writer.flushChunk(), WriteStatus::kOk);
    boundaries.push_back(writer.bytesWritten());
  }
  EXPECT_EQ(writer.close(), WriteStatus::kOk);
  return boundaries;
}

void expectFirstMessages(const test::StreamRead& read, std::size_t n) {
  ASSERT_EQ(read.messages.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(read.messages[i].sequence, i);
    EXPECT_EQ(read.messages[i].data, payload(static_cast<std::uint32_t>(i)));
  }
}

class McapTruncation : public ::testing::TestWithParam<Compression> {};

TEST_P(McapTruncation, ACopyCutAnywhereStreamsEveryChunkBeforeTheCut) {
  const fs::path path = tempFile("cut_" + std::to_string(static_cast<int>(GetParam())) + ".mcap");
  constexpr int kChunks = 4;
  constexpr int kPerChunk = 50;
  const std::vector<std::uint64_t> b = writeChunks(path, GetParam(), kChunks, kPerChunk);
  const std::vector<std::uint8_t> file = test::readFile(path.string());
  for (int k = 0; k < kChunks; ++k) {
    // Between the end of chunk k-1's indexes (lo) and of chunk k's (hi): the Chunk record, then
    // its Message Index records. A cut keeps chunk k once its Chunk record is whole.
    const std::uint64_t lo = b[static_cast<std::size_t>(k)];
    const std::uint64_t hi = b[static_cast<std::size_t>(k) + 1];
    const test::Walk between = test::walkRecords(file, lo, hi);
    ASSERT_GE(between.records.size(), 3u);  // the chunk and the indexes of channels /a and /b
    ASSERT_EQ(between.records[0].opcode, 0x06);
    const std::uint64_t chunk_end = lo + between.records[0].length();
    const auto before = static_cast<std::size_t>(k * kPerChunk);
    const auto with_k = static_cast<std::size_t>((k + 1) * kPerChunk);
    const std::vector<std::pair<std::uint64_t, std::size_t>> cuts = {{lo, before},
                                                                     {lo + 1, before},
                                                                     {lo + 9, before},
                                                                     {(lo + chunk_end) / 2, before},
                                                                     {chunk_end - 1, before},
                                                                     {chunk_end, with_k},
                                                                     {chunk_end + 5, with_k},
                                                                     {hi - 1, with_k},
                                                                     {hi, with_k}};
    for (const auto& [cut, expected] : cuts) {
      SCOPED_TRACE("cut at " + std::to_string(cut) + " in chunk " + std::to_string(k));
      const test::StreamRead read = test::streamRead(std::span(file).first(cut));
      EXPECT_FALSE(read.reached_footer);
      EXPECT_EQ(read.channels.size(), 2u);  // written through before any chunk
      expectFirstMessages(read, expected);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapTruncation,
                         ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const auto& info) {
                           return std::string(info.param == Compression::kNone ? "none"
                                                                               : compressionName(info.param));
                         });

TEST(McapWriter, LeavesEveryFlushedChunkReadableWhenTheProcessIsKilled) {
  const fs::path path = tempFile("killed.mcap");
  constexpr int kFlushed = 300;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child: flush kFlushed messages, buffer more, then die without closing anything.
    McapWriter writer(path);
    const std::uint16_t ch = writer.addChannel("/a", "json", 0);
    for (std::uint32_t i = 0; i < kFlushed; ++i) {
      if (writer.write(ch, i, i, i, payload(i)) != WriteStatus::kOk) ::_exit(3);
    }
    if (writer.flushChunk() != WriteStatus::kOk) ::_exit(4);
    for (std::uint32_t i = kFlushed; i < kFlushed + 100; ++i) (void)writer.write(ch, i, i, i, payload(i));
    ::raise(SIGKILL);
    ::_exit(5);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  const std::vector<std::uint8_t> file = test::readFile(path.string());
  const test::Walk walk = test::walkRecords(file, 8, file.size());
  EXPECT_FALSE(walk.cut);  // the file ends on a whole record: the chunk's last message index
  EXPECT_EQ(walk.end, file.size());
  const test::StreamRead read = test::streamRead(file);
  EXPECT_FALSE(read.reached_footer);
  EXPECT_EQ(read.channels.size(), 1u);
  expectFirstMessages(read, kFlushed);
}

}  // namespace
}  // namespace aerobat::mcap
