#pragma once
/// \file mcap_writer.hpp
/// Writes an MCAP file (https://mcap.dev/spec) that Foxglove and the @mcap/* readers open:
///
///   magic, Header(profile, library "aerobat")
///   Schema / Channel records, each written when added (before any message that uses it)
///   Chunk (zstd | lz4 | none) + one Message Index per channel in it, repeated
///   Metadata records where addMetadata() was called
///   Data End (CRC-32 of every byte before it, leading magic included)
///   summary: Schemas, Channels, Statistics, Chunk Indexes, Metadata Indexes (grouped by opcode)
///   Summary Offsets (one per group), Footer (summary CRC), magic
///
/// Messages are buffered in memory into the current chunk; a chunk is compressed and written
/// when its uncompressed records reach McapWriterOptions::chunk_size_bytes, on flushChunk(), and
/// at close(). A chunk whose compressed form is not smaller than its records is stored
/// uncompressed (compression "" for that chunk), which the format allows chunk by chunk.
///
/// Crash safety: when flushChunk() (or a write() that fills a chunk) returns kOk, the whole
/// chunk and its message indexes have been handed to the kernel with write(2): no user-space
/// buffer holds them. If the process then dies by any means (SIGKILL, abort, OOM killer), the
/// file ends on that chunk's records or later, and a streaming reader (e.g. @mcap/core's
/// McapStreamReader) reads every message of every whole chunk before the cut; only the messages
/// still buffered in the current chunk are lost. Call flushChunk() periodically to bound that
/// loss in time. The bytes survive a power cut or kernel crash only with
/// McapWriterOptions::sync (fdatasync(2) after every chunk and at close). Schema, Channel and
/// Metadata records are written through at once, so even a file cut before its first chunk names
/// its channels. An indexed reader needs the summary, i.e. a file that close() finished.
///
/// Threads: not thread-safe by design: one thread (the flight recorder's writer thread) owns
/// the writer and makes every call. It is neither copyable nor movable.
///
/// Errors: the constructors throw std::system_error when the file cannot be created or the
/// magic and header cannot be written. After that nothing throws except std::bad_alloc (and
/// std::logic_error from addSchema()/addChannel() for a caller's mistake): write(),
/// flushChunk(), addMetadata() and close() return a WriteStatus; the first I/O error is latched
/// (every later call returns kIoError, error() says what failed) and no further byte is written.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aerobat/mcap/compression.hpp"
#include "aerobat/mcap/mcap_records.hpp"
#include "aerobat/mcap/record_buffer.hpp"

namespace aerobat::mcap {

class ChunkCompressor;
class FileOutput;

/// How a writer lays out its file.
struct McapWriterOptions {
  /// Header profile ("" = none of the well-known profiles; custom ones start with "x-").
  std::string profile;
  Compression compression = Compression::kZstd;
  /// A chunk is written once its uncompressed records reach this many bytes.
  std::size_t chunk_size_bytes = std::size_t{1} << 20;
  /// zstd level: 1, the fastest; on JSON messages it compresses about as well as zstd's
  /// default 3 for less CPU (tests/mcap/bench/bench_mcap_writer).
  int zstd_level = 1;
  /// fdatasync(2) after every chunk and at close(): the chunks also survive a power cut.
  bool sync = false;
};

/// Result of a call that may write to the file.
enum class WriteStatus : std::uint8_t {
  kOk,
  kUnknownChannel,  // write() to a channel id addChannel() never returned; nothing written
  kIoError,         // a write(2)/fdatasync(2)/close(2) failed (latched; see error())
  kClosed,          // the writer was closed
};

/// Chunked, indexed MCAP file writer. See the file comment for layout, crash safety, threads.
class McapWriter {
 public:
  /// Creates (or truncates) `path`, mode 0644, and writes the magic and Header.
  /// Throws std::system_error naming the path.
  explicit McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  /// Writes to an open descriptor (e.g. from a recorder that opened the run directory first),
  /// starting at its current offset, which must be 0 for a valid file. `owns_fd`: close(2) it at
  /// close(). Throws std::system_error if the magic and Header cannot be written.
  McapWriter(int fd, bool owns_fd, McapWriterOptions options = {});
  /// Finishes the file (close()) if still open; a failure is lost: call close() to see it.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  McapWriter(McapWriter&&) = delete;
  McapWriter& operator=(McapWriter&&) = delete;

  /// Registers a schema (e.g. name "foxglove.PoseInFrame", encoding "jsonschema", data its JSON
  /// Schema text) and writes its record; returns its id (1, 2, ...; 0 means "no schema").
  /// Throws std::logic_error past 65535 schemas or after close().
  [[nodiscard]] std::uint16_t addSchema(std::string_view name, std::string_view encoding,
                                        std::string_view data);
  /// Registers a channel (message_encoding e.g. "json"; schema_id 0 or an addSchema() id) and
  /// writes its record; returns its id (1, 2, ...). Throws std::logic_error for an unknown
  /// schema id, past 65535 channels or after close().
  [[nodiscard]] std::uint16_t addChannel(std::string_view topic, std::string_view message_encoding,
                                         std::uint16_t schema_id, KeyValueMap metadata = {});
  /// Writes a Metadata record (e.g. name "run", the mission and git revision) into the data
  /// section; it is indexed in the summary.
  [[nodiscard]] WriteStatus addMetadata(std::string_view name, const KeyValueMap& metadata);

  /// Appends one message to the current chunk; writes the chunk when it is full. Times are ns
  /// on the recording's clock; `log_time_ns` orders messages in indexed readers.
  [[nodiscard]] WriteStatus write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                                  std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  /// write() of text data (JSON messages).
  [[nodiscard]] WriteStatus write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                                  std::uint64_t publish_time_ns, std::string_view data);
  /// Compresses and writes the current chunk and its message indexes (nothing if it is empty),
  /// then fdatasync(2)s when options.sync. On kOk those messages survive the process's death.
  [[nodiscard]] WriteStatus flushChunk();
  /// Writes the last chunk, Data End, the summary, Summary Offsets, Footer and magic, and closes
  /// an owned descriptor. Idempotent: a second call returns the first one's result.
  [[nodiscard]] WriteStatus close();

  /// Messages accepted by write() so far (including those still buffered).
  [[nodiscard]] std::uint64_t messageCount() const noexcept { return message_count_; }
  /// Chunks written to the file so far.
  [[nodiscard]] std::size_t chunkCount() const noexcept { return chunk_indexes_.size(); }
  /// Bytes handed to the kernel so far.
  [[nodiscard]] std::uint64_t bytesWritten() const noexcept;
  /// Bytes of messages buffered in the current chunk, not yet in the file.
  [[nodiscard]] std::size_t bufferedBytes() const noexcept { return chunk_.size(); }
  /// The first I/O failure ("write: No space left on device"), or "" if none.
  [[nodiscard]] const std::string& error() const noexcept;

 private:
  /// One channel's state: its record (summary copy) and its messages in the current chunk.
  struct ChannelState {
    ChannelRecord record;
    std::uint64_t message_count = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_index;  // (log_time, offset in chunk)
  };

  void writeHeader();
  /// Writes `records` straight to the file (records outside chunks); latches an I/O error.
  WriteStatus writeThrough(const RecordBuffer& records);
  /// Builds the chunk's Message Index records into index_ and the Chunk Index for the summary.
  void buildMessageIndexes(ChunkIndexRecord& index);
  /// The summary section from Data End on, as one buffer (data section CRC passed in).
  void buildSummary(RecordBuffer& out, std::uint64_t data_end_offset, std::uint32_t data_crc) const;
  [[nodiscard]] WriteStatus status() const noexcept;

  McapWriterOptions options_;
  std::unique_ptr<FileOutput> out_;
  std::unique_ptr<ChunkCompressor> compressor_;
  std::vector<SchemaRecord> schemas_;   // id = index + 1
  std::vector<ChannelState> channels_;  // id = index + 1
  std::vector<ChunkIndexRecord> chunk_indexes_;
  std::vector<MetadataIndexRecord> metadata_indexes_;
  RecordBuffer chunk_;       // the current chunk's uncompressed records
  RecordBuffer chunk_head_;  // a Chunk record's prefix, written before its records
  RecordBuffer index_;       // the Message Index records written after a chunk
  RecordBuffer scratch_;     // records written through (schemas, channels, metadata)
  std::uint64_t chunk_start_ns_ = 0;
  std::uint64_t chunk_end_ns_ = 0;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_ns_ = 0;
  std::uint64_t end_ns_ = 0;
  bool closed_ = false;
  WriteStatus close_status_ = WriteStatus::kOk;
};

}  // namespace aerobat::mcap
