// Record serialisation byte for byte against the specification's field tables, worked by hand.
#include "aerobat/mcap/mcap_records.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "aerobat/mcap/compression.hpp"

namespace aerobat::mcap {
namespace {

// The expected byte tables are laid out one field a line.
// clang-format off
std::vector<std::uint8_t> bytesOf(const RecordBuffer& b) { return {b.bytes().begin(), b.bytes().end()}; }

TEST(McapRecords, HeaderIsOpcodeLengthAndTwoPrefixedStrings) {
  RecordBuffer b;
  appendHeader(b, "p", "ab");
  const std::vector<std::uint8_t> expected = {0x01, 11, 0, 0, 0, 0, 0, 0, 0,  // opcode, length 4+1+4+2
                                              1,    0,  0, 0, 'p',            // profile
                                              2,    0,  0, 0, 'a', 'b'};      // library
  EXPECT_EQ(bytesOf(b), expected);
}

TEST(McapRecords, MessageFieldsAreLittleEndianAndDataRunsToTheRecordEnd) {
  RecordBuffer b;
  const std::vector<std::uint8_t> data = {0xAA, 0xBB};
  appendMessage(b, 0x0102, 0x03040506, 0x0708090A0B0C0D0Eull, 0x1112131415161718ull, data);
  const std::vector<std::uint8_t> expected = {
      0x05, 24,   0,    0,    0,    0,    0,    0,    0,     // opcode, length 2+4+8+8+2
      0x02, 0x01,                                            // channel_id
      0x06, 0x05, 0x04, 0x03,                                // sequence
      0x0E, 0x0D, 0x0C, 0x0B, 0x0A, 0x09, 0x08, 0x07,        // log_time
      0x18, 0x17, 0x16, 0x15, 0x14, 0x13, 0x12, 0x11,        // publish_time
      0xAA, 0xBB};
  EXPECT_EQ(bytesOf(b), expected);
}

TEST(McapRecords, ChannelMetadataIsAByteLengthPrefixedMap) {
  RecordBuffer b;
  appendChannel(b, ChannelRecord{7, 2, "/t", "json", {{"k", "vv"}}});
  const std::vector<std::uint8_t> expected = {
      0x04, 33, 0, 0, 0, 0, 0, 0, 0,                 // opcode, length 2+2+6+8+15
      7,    0,                                       // id
      2,    0,                                       // schema_id
      2,    0, 0, 0, '/', 't',                       // topic
      4,    0, 0, 0, 'j', 's', 'o', 'n',             // message_encoding
      11,   0, 0, 0,                                 // map byte length: 4+1+4+2
      1,    0, 0, 0, 'k', 2, 0, 0, 0, 'v', 'v'};
  EXPECT_EQ(bytesOf(b), expected);
}

TEST(McapRecords, ChunkPrefixCountsTheRecordsThatFollowIt) {
  RecordBuffer b;
  appendChunkPrefix(b, ChunkHeader{1, 2, 100, 0xDEADBEEF, "lz4", 40});
  ASSERT_EQ(b.size(), chunkPrefixBytes("lz4"));
  // Content length: 8+8+8+4 + (4+3) + 8 + 40 records bytes.
  EXPECT_EQ(b.bytes()[0], 0x06);
  EXPECT_EQ(b.bytes()[1], 8 + 8 + 8 + 4 + 7 + 8 + 40);
  // The records length field (last 8 bytes of the prefix).
  EXPECT_EQ(b.bytes()[b.size() - 8], 40);
}

TEST(McapRecords, FooterPrefixIsTheTwentyByteRecordWithoutItsCrc) {
  RecordBuffer b;
  appendFooterPrefix(b, 0x100, 0x200);
  const std::vector<std::uint8_t> expected = {
      0x02, 20,   0, 0, 0, 0, 0, 0, 0,  // opcode, length 8+8+4
      0x00, 0x01, 0, 0, 0, 0, 0, 0,     // summary_start
      0x00, 0x02, 0, 0, 0, 0, 0, 0};    // summary_offset_start
  EXPECT_EQ(bytesOf(b), expected);
}

// clang-format on

TEST(McapRecords, CompressionNamesRoundTripThroughConfigurationText) {
  EXPECT_EQ(compressionName(Compression::kNone), "");
  EXPECT_EQ(compressionName(Compression::kZstd), "zstd");
  EXPECT_EQ(compressionName(Compression::kLz4), "lz4");
  EXPECT_EQ(parseCompression("none"), Compression::kNone);
  EXPECT_EQ(parseCompression("zstd"), Compression::kZstd);
  EXPECT_EQ(parseCompression("lz4"), Compression::kLz4);
  EXPECT_FALSE(parseCompression("gzip").has_value());
}

}  // namespace
}  // namespace aerobat::mcap
