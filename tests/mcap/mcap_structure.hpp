#pragma once
/// \file mcap_structure.hpp
/// checkStructure(): every structural rule of a finished MCAP file that the writer's tests
/// assert, as GoogleTest expectations, on top of mcap_test_reader.hpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "mcap_test_reader.hpp"

namespace aerobat::mcap::test {

/// What the summary of a finished file says.
struct SummaryView {
  std::map<std::uint16_t, std::string> schemas;   // id -> name
  std::map<std::uint16_t, std::string> channels;  // id -> topic
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint64_t start = 0;
  std::uint64_t end = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  std::vector<std::string> chunk_compressions;  // per chunk, file order
  std::vector<std::string> metadata_names;
};

/// A Chunk Index checked against the chunk and message indexes it points to.
inline void checkChunkIndex(std::span<const std::uint8_t> file, Cursor c, SummaryView& view) {
  const std::uint64_t start = c.u64();
  const std::uint64_t end = c.u64();
  const std::uint64_t chunk_offset = c.u64();
  const std::uint64_t chunk_length = c.u64();
  const auto index_offsets = c.idMap();
  const std::uint64_t index_length = c.u64();
  const std::string compression = c.string();
  const std::uint64_t compressed_size = c.u64();
  const std::uint64_t uncompressed_size = c.u64();
  ASSERT_LE(chunk_offset + chunk_length + index_length, file.size());
  const Walk at_chunk = walkRecords(file, chunk_offset, chunk_offset + chunk_length);
  ASSERT_EQ(at_chunk.records.size(), 1u);
  ASSERT_EQ(at_chunk.records[0].opcode, 0x06);
  const TestChunk chunk = parseChunk(at_chunk.records[0].content);
  EXPECT_EQ(chunk.start, start);
  EXPECT_EQ(chunk.end, end);
  EXPECT_EQ(chunk.compression, compression);
  EXPECT_EQ(chunk.compressed_size, compressed_size);
  EXPECT_EQ(chunk.uncompressed_size, uncompressed_size);
  view.chunk_compressions.push_back(compression);
  // The message indexes follow the chunk back to back and list every message in it.
  const Walk indexes =
      walkRecords(file, chunk_offset + chunk_length, chunk_offset + chunk_length + index_length);
  EXPECT_FALSE(indexes.cut);
  EXPECT_EQ(indexes.records.size(), index_offsets.size());
  std::size_t indexed = 0;
  for (const auto& [channel, offset] : index_offsets) {
    const auto it = std::find_if(indexes.records.begin(), indexes.records.end(),
                                 [&](const RawRecord& r) { return r.offset == offset; });
    ASSERT_NE(it, indexes.records.end()) << "message index of channel " << channel << " not at " << offset;
    ASSERT_EQ(it->opcode, 0x07);
    Cursor ic(it->content);
    EXPECT_EQ(ic.u16(), channel);
    Cursor entries(ic.take(ic.u32()));
    std::uint64_t previous = 0;
    while (!entries.atEnd()) {
      const std::uint64_t log_time = entries.u64();
      const std::uint64_t record_offset = entries.u64();
      EXPECT_GE(log_time, previous) << "message index not in log-time order";
      previous = log_time;
      const Walk one = walkRecords(chunk.records, record_offset, chunk.records.size());
      ASSERT_FALSE(one.records.empty());
      ASSERT_EQ(one.records[0].opcode, 0x05);
      const TestMessage m = parseMessage(one.records[0].content);
      EXPECT_EQ(m.channel_id, channel);
      EXPECT_EQ(m.log_time, log_time);
      EXPECT_GE(log_time, start);
      EXPECT_LE(log_time, end);
      ++indexed;
    }
  }
  const Walk inner = walkRecords(chunk.records, 0, chunk.records.size());
  EXPECT_EQ(indexed,
            static_cast<std::size_t>(std::count_if(inner.records.begin(), inner.records.end(),
                                                   [](const RawRecord& r) { return r.opcode == 0x05; })));
}

/// Reads one summary record into `view`, checking what it points to.
inline void readSummaryRecord(std::span<const std::uint8_t> file, const RawRecord& r, SummaryView& view) {
  Cursor c(r.content);
  if (r.opcode == 0x03) {
    const std::uint16_t id = c.u16();
    view.schemas[id] = c.string();
  } else if (r.opcode == 0x04) {
    const std::uint16_t id = c.u16();
    c.u16();
    view.channels[id] = c.string();
  } else if (r.opcode == 0x0B) {
    view.message_count = c.u64();
    EXPECT_EQ(c.u16(), view.schemas.size());
    EXPECT_EQ(c.u32(), view.channels.size()) << "channels must precede statistics";
    EXPECT_EQ(c.u32(), 0u);  // attachments
    view.metadata_count = c.u32();
    view.chunk_count = c.u32();
    view.start = c.u64();
    view.end = c.u64();
    for (const auto& [id, n] : c.idMap()) view.channel_counts[id] = n;
  } else if (r.opcode == 0x08) {
    checkChunkIndex(file, c, view);
  } else if (r.opcode == 0x0D) {
    const std::uint64_t offset = c.u64();
    const std::uint64_t length = c.u64();
    const std::string name = c.string();
    const Walk w = walkRecords(file, offset, offset + length);
    ASSERT_EQ(w.records.size(), 1u);
    EXPECT_EQ(w.records[0].opcode, 0x0C);
    EXPECT_EQ(Cursor(w.records[0].content).string(), name);
    view.metadata_names.push_back(name);
  } else {
    ADD_FAILURE() << "opcode " << int(r.opcode) << " not expected in the summary";
  }
}

/// Magic at both ends, a whole-record walk, Data End CRC, footer -> summary offsets -> groups,
/// summary CRC, and every chunk index against its chunk and message indexes.
inline SummaryView checkStructure(std::span<const std::uint8_t> file) {
  SummaryView view;
  EXPECT_GE(file.size(), 16u);
  if (file.size() < 16) return view;
  EXPECT_TRUE(std::equal(kMcapMagic.begin(), kMcapMagic.end(), file.begin()));
  EXPECT_TRUE(std::equal(kMcapMagic.begin(), kMcapMagic.end(), file.end() - 8));
  const Walk walk = walkRecords(file, 8, file.size() - 8);
  EXPECT_FALSE(walk.cut);
  EXPECT_EQ(walk.end, file.size() - 8);
  if (walk.records.size() < 3) return view;
  EXPECT_EQ(walk.records.front().opcode, 0x01);
  const RawRecord& footer = walk.records.back();
  EXPECT_EQ(footer.opcode, 0x02);
  Cursor f(footer.content);
  const std::uint64_t summary_start = f.u64();
  const std::uint64_t summary_offset_start = f.u64();
  const std::uint32_t summary_crc = f.u32();
  // Data End is the record just before the summary; its CRC covers every byte before it.
  const auto data_end = std::find_if(walk.records.begin(), walk.records.end(),
                                     [](const RawRecord& r) { return r.opcode == 0x0F; });
  EXPECT_NE(data_end, walk.records.end());
  if (data_end == walk.records.end()) return view;
  EXPECT_EQ(Cursor(data_end->content).u32(), zlibCrc(file.subspan(0, data_end->offset)));
  EXPECT_EQ(data_end->offset + data_end->length(), summary_start);
  EXPECT_EQ(summary_crc, zlibCrc(file.subspan(summary_start, footer.offset + 1 + 8 + 16 - summary_start)));
  // Summary offsets tile the summary, one group per opcode, each group all of its opcode.
  std::uint64_t expected_group_start = summary_start;
  for (const RawRecord& so : walkRecords(file, summary_offset_start, footer.offset).records) {
    EXPECT_EQ(so.opcode, 0x0E);
    Cursor c(so.content);
    const std::uint8_t group_opcode = c.u8();
    const std::uint64_t start = c.u64();
    const std::uint64_t length = c.u64();
    EXPECT_EQ(start, expected_group_start);
    expected_group_start = start + length;
    const Walk group = walkRecords(file, start, start + length);
    EXPECT_FALSE(group.cut);
    for (const RawRecord& r : group.records) {
      EXPECT_EQ(r.opcode, group_opcode);
      readSummaryRecord(file, r, view);
    }
  }
  EXPECT_EQ(expected_group_start, summary_offset_start);
  const auto chunks = std::count_if(walk.records.begin(), walk.records.end(),
                                    [](const RawRecord& r) { return r.opcode == 0x06; });
  EXPECT_EQ(view.chunk_count, static_cast<std::uint32_t>(chunks));
  EXPECT_EQ(view.chunk_compressions.size(), static_cast<std::size_t>(chunks));
  return view;
}

}  // namespace aerobat::mcap::test
