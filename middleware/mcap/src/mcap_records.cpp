#include "aerobat/mcap/mcap_records.hpp"

namespace aerobat::mcap {

namespace {

std::size_t begin(RecordBuffer& out, Opcode op) {
  return out.beginRecord(static_cast<std::uint8_t>(op));
}

void appendMap(RecordBuffer& out, const KeyValueMap& map) {
  const std::size_t length = out.beginLength32();
  for (const auto& [key, value] : map) {
    out.string(key);
    out.string(value);
  }
  out.endLength32(length);
}

void appendIdMap(RecordBuffer& out, std::span<const std::pair<std::uint16_t, std::uint64_t>> map) {
  const std::size_t length = out.beginLength32();
  for (const auto& [id, value] : map) {
    out.u16(id);
    out.u64(value);
  }
  out.endLength32(length);
}

}  // namespace

std::size_t chunkPrefixBytes(std::string_view compression) noexcept {
  // message_start_time, message_end_time, uncompressed_size (8 each), uncompressed_crc (4),
  // compression (4 + N), records length (8).
  return RecordBuffer::kRecordPrefixBytes + 8 + 8 + 8 + 4 + 4 + compression.size() + 8;
}

void appendHeader(RecordBuffer& out, std::string_view profile, std::string_view library) {
  const std::size_t r = begin(out, Opcode::kHeader);
  out.string(profile);
  out.string(library);
  out.endRecord(r);
}

void appendSchema(RecordBuffer& out, const SchemaRecord& schema) {
  const std::size_t r = begin(out, Opcode::kSchema);
  out.u16(schema.id);
  out.string(schema.name);
  out.string(schema.encoding);
  out.string(schema.data);  // uint32 length-prefixed bytes: the same framing as a string
  out.endRecord(r);
}

void appendChannel(RecordBuffer& out, const ChannelRecord& channel) {
  const std::size_t r = begin(out, Opcode::kChannel);
  out.u16(channel.id);
  out.u16(channel.schema_id);
  out.string(channel.topic);
  out.string(channel.message_encoding);
  appendMap(out, channel.metadata);
  out.endRecord(r);
}

void appendMessage(RecordBuffer& out, std::uint16_t channel_id, std::uint32_t sequence,
                   std::uint64_t log_time, std::uint64_t publish_time, std::span<const std::uint8_t> data) {
  // The length is known up front: no patching on the hot path.
  out.u8(static_cast<std::uint8_t>(Opcode::kMessage));
  out.u64(2 + 4 + 8 + 8 + data.size());
  out.u16(channel_id);
  out.u32(sequence);
  out.u64(log_time);
  out.u64(publish_time);
  out.raw(data);
}

void appendChunkPrefix(RecordBuffer& out, const ChunkHeader& header) {
  out.u8(static_cast<std::uint8_t>(Opcode::kChunk));
  out.u64(chunkPrefixBytes(header.compression) - RecordBuffer::kRecordPrefixBytes + header.records_size);
  out.u64(header.message_start_time);
  out.u64(header.message_end_time);
  out.u64(header.uncompressed_size);
  out.u32(header.uncompressed_crc);
  out.string(header.compression);
  out.u64(header.records_size);
}

void appendMessageIndex(RecordBuffer& out, std::uint16_t channel_id,
                        std::span<const std::pair<std::uint64_t, std::uint64_t>> entries) {
  const std::size_t r = begin(out, Opcode::kMessageIndex);
  out.u16(channel_id);
  const std::size_t length = out.beginLength32();
  for (const auto& [log_time, offset] : entries) {
    out.u64(log_time);
    out.u64(offset);
  }
  out.endLength32(length);
  out.endRecord(r);
}

void appendChunkIndex(RecordBuffer& out, const ChunkIndexRecord& index) {
  const std::size_t r = begin(out, Opcode::kChunkIndex);
  out.u64(index.message_start_time);
  out.u64(index.message_end_time);
  out.u64(index.chunk_start_offset);
  out.u64(index.chunk_length);
  appendIdMap(out, index.message_index_offsets);
  out.u64(index.message_index_length);
  out.string(index.compression);
  out.u64(index.compressed_size);
  out.u64(index.uncompressed_size);
  out.endRecord(r);
}

void appendStatistics(RecordBuffer& out, const StatisticsRecord& stats) {
  const std::size_t r = begin(out, Opcode::kStatistics);
  out.u64(stats.message_count);
  out.u16(stats.schema_count);
  out.u32(stats.channel_count);
  out.u32(stats.attachment_count);
  out.u32(stats.metadata_count);
  out.u32(stats.chunk_count);
  out.u64(stats.message_start_time);
  out.u64(stats.message_end_time);
  appendIdMap(out, stats.channel_message_counts);
  out.endRecord(r);
}

void appendMetadata(RecordBuffer& out, std::string_view name, const KeyValueMap& metadata) {
  const std::size_t r = begin(out, Opcode::kMetadata);
  out.string(name);
  appendMap(out, metadata);
  out.endRecord(r);
}

void appendMetadataIndex(RecordBuffer& out, const MetadataIndexRecord& index) {
  const std::size_t r = begin(out, Opcode::kMetadataIndex);
  out.u64(index.offset);
  out.u64(index.length);
  out.string(index.name);
  out.endRecord(r);
}

void appendSummaryOffset(RecordBuffer& out, Opcode group_opcode, std::uint64_t group_start,
                         std::uint64_t group_length) {
  const std::size_t r = begin(out, Opcode::kSummaryOffset);
  out.u8(static_cast<std::uint8_t>(group_opcode));
  out.u64(group_start);
  out.u64(group_length);
  out.endRecord(r);
}

void appendDataEnd(RecordBuffer& out, std::uint32_t data_section_crc) {
  const std::size_t r = begin(out, Opcode::kDataEnd);
  out.u32(data_section_crc);
  out.endRecord(r);
}

void appendFooterPrefix(RecordBuffer& out, std::uint64_t summary_start, std::uint64_t summary_offset_start) {
  out.u8(static_cast<std::uint8_t>(Opcode::kFooter));
  out.u64(8 + 8 + 4);
  out.u64(summary_start);
  out.u64(summary_offset_start);
}

}  // namespace aerobat::mcap
