#pragma once
/// \file mcap_records.hpp
/// The MCAP records aerobat writes, each serialised by one append function into a
/// RecordBuffer exactly as the specification's field tables lay it out (https://mcap.dev/spec,
/// major version 0). Times are uint64 nanoseconds; offsets are bytes from the start of the file.
///
/// Threads: free functions over caller-owned buffers; no shared state.

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aerobat/mcap/record_buffer.hpp"

namespace aerobat::mcap {

/// The 8 bytes at both ends of every MCAP file: 0x89 "MCAP" '0' (major version) "\r\n".
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Record opcodes (spec "Records").
enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Map<string, string> (channel metadata, Metadata records); keys unique and sorted.
using KeyValueMap = std::map<std::string, std::string>;

/// Schema record: id != 0; `data` is the schema text/bytes in `encoding` (e.g. "jsonschema").
struct SchemaRecord {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

/// Channel record: schema_id 0 means "no schema".
struct ChannelRecord {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  KeyValueMap metadata;
};

/// The fixed fields of a Chunk record (its `records` bytes are passed beside it).
struct ChunkHeader {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string_view compression;    // "", "zstd" or "lz4"
  std::uint64_t records_size = 0;  // bytes of the (compressed) records field that follows
};

/// Chunk Index record (summary): where a chunk and its message indexes are.
struct ChunkIndexRecord {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;  // whole record, opcode and length prefix included
  std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;  // channel -> offset
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

/// Statistics record (summary). channel_message_counts: channel id -> messages, ascending ids.
struct StatisticsRecord {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> channel_message_counts;
};

/// Metadata Index record (summary).
struct MetadataIndexRecord {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;  // whole record, opcode and length prefix included
  std::string name;
};

/// Bytes of a Chunk record before its records field: framing, fixed fields, compression string.
[[nodiscard]] std::size_t chunkPrefixBytes(std::string_view compression) noexcept;

void appendHeader(RecordBuffer& out, std::string_view profile, std::string_view library);
void appendSchema(RecordBuffer& out, const SchemaRecord& schema);
void appendChannel(RecordBuffer& out, const ChannelRecord& channel);
/// Message record; `data` is the rest of the record (no length prefix of its own).
void appendMessage(RecordBuffer& out, std::uint16_t channel_id, std::uint32_t sequence,
                   std::uint64_t log_time, std::uint64_t publish_time, std::span<const std::uint8_t> data);
/// The Chunk record up to (not including) its records bytes, whose size header.records_size gives.
void appendChunkPrefix(RecordBuffer& out, const ChunkHeader& header);
/// Message Index record: (log_time, offset in the uncompressed chunk records) per message.
void appendMessageIndex(RecordBuffer& out, std::uint16_t channel_id,
                        std::span<const std::pair<std::uint64_t, std::uint64_t>> entries);
void appendChunkIndex(RecordBuffer& out, const ChunkIndexRecord& index);
void appendStatistics(RecordBuffer& out, const StatisticsRecord& stats);
void appendMetadata(RecordBuffer& out, std::string_view name, const KeyValueMap& metadata);
void appendMetadataIndex(RecordBuffer& out, const MetadataIndexRecord& index);
void appendSummaryOffset(RecordBuffer& out, Opcode group_opcode, std::uint64_t group_start,
                         std::uint64_t group_length);
void appendDataEnd(RecordBuffer& out, std::uint32_t data_section_crc);
/// The Footer up to its summary_crc field, which covers summary start .. these bytes (spec).
void appendFooterPrefix(RecordBuffer& out, std::uint64_t summary_start, std::uint64_t summary_offset_start);

}  // namespace aerobat::mcap
