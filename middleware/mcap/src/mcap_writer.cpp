#include "aerobat/mcap/mcap_writer.hpp"

#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "chunk_compressor.hpp"
#include "file_output.hpp"

namespace aerobat::mcap {

namespace {

constexpr std::size_t kMaxIds = std::numeric_limits<std::uint16_t>::max();
constexpr std::size_t kMaxReserve = std::size_t{64} << 20;

int createFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "mcap: cannot create " + path.string());
  return fd;
}

/// One summary group: records of one opcode, contiguous in the file.
struct Group {
  Opcode opcode;
  std::uint64_t start;
  std::uint64_t length;
};

/// Appends what `append` writes as a group of `op` records at file offset `base` + buffer position.
template <typename Append>
void appendGroup(RecordBuffer& out, std::uint64_t base, Opcode op, std::vector<Group>& groups,
                 Append&& append) {
  const std::size_t begin = out.size();
  append();
  if (out.size() > begin) groups.push_back(Group{op, base + begin, out.size() - begin});
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : McapWriter(createFile(path), true, std::move(options)) {}

McapWriter::McapWriter(int fd, bool owns_fd, McapWriterOptions options)
    : options_(std::move(options)),
      out_(std::make_unique<FileOutput>(fd, owns_fd)),
      compressor_(std::make_unique<ChunkCompressor>(options_.zstd_level)) {
  if (fd < 0) throw std::system_error(EBADF, std::generic_category(), "mcap: invalid file descriptor");
  // Room for a full chunk and the message that overflows it (capped: a huge threshold means
  // "flush by hand", not "reserve that much").
  chunk_.reserve(
      std::min<std::size_t>(options_.chunk_size_bytes + options_.chunk_size_bytes / 4, kMaxReserve));
  writeHeader();
}

McapWriter::~McapWriter() {
  if (closed_) return;
  try {
    (void)close();
  } catch (...) {
    // Out of memory while finishing: the chunks already written stay readable.
  }
}

void McapWriter::writeHeader() {
  scratch_.clear();
  scratch_.raw(std::span<const std::uint8_t>(kMagic));
  appendHeader(scratch_, options_.profile, "aerobat");
  if (!out_->write({scratch_.bytes()})) {
    throw std::system_error(out_->errorNumber(), std::generic_category(), "mcap: cannot write the header");
  }
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (closed_) throw std::logic_error("mcap: addSchema after close");
  if (schemas_.size() >= kMaxIds) throw std::logic_error("mcap: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back(SchemaRecord{id, std::string(name), std::string(encoding), std::string(data)});
  scratch_.clear();
  appendSchema(scratch_, schemas_.back());
  (void)writeThrough(scratch_);  // a failure is latched and returned by the next write
  return id;
}

std::uint16_t McapWriter::addChannel(std::string_view topic, std::string_view message_encoding,
                                     std::uint16_t schema_id, KeyValueMap metadata) {
  if (closed_) throw std::logic_error("mcap: addChannel after close");
  if (schema_id > schemas_.size()) {
    throw std::logic_error("mcap: channel " + std::string(topic) + " names unknown schema id " +
                           std::to_string(schema_id));
  }
  if (channels_.size() >= kMaxIds) throw std::logic_error("mcap: more than 65535 channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  ChannelState& state = channels_.emplace_back();
  state.record =
      ChannelRecord{id, schema_id, std::string(topic), std::string(message_encoding), std::move(metadata)};
  scratch_.clear();
  appendChannel(scratch_, state.record);
  (void)writeThrough(scratch_);
  return id;
}

WriteStatus McapWriter::addMetadata(std::string_view name, const KeyValueMap& metadata) {
  const std::uint64_t offset = out_->position();
  scratch_.clear();
  appendMetadata(scratch_, name, metadata);
  const WriteStatus s = writeThrough(scratch_);
  if (s == WriteStatus::kOk)
    metadata_indexes_.push_back(MetadataIndexRecord{offset, scratch_.size(), std::string(name)});
  return s;
}

WriteStatus McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                              std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (closed_ || out_->failed()) return status();
  if (channel_id == 0 || channel_id > channels_.size()) return WriteStatus::kUnknownChannel;
  ChannelState& channel = channels_[channel_id - 1];
  if (chunk_.empty()) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  } else {
    chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
    chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  }
  if (message_count_ == 0) {
    start_ns_ = end_ns_ = log_time_ns;
  } else {
    start_ns_ = std::min(start_ns_, log_time_ns);
    end_ns_ = std::max(end_ns_, log_time_ns);
  }
  channel.chunk_index.emplace_back(log_time_ns, chunk_.size());
  appendMessage(chunk_, channel_id, sequence, log_time_ns, publish_time_ns, data);
  ++channel.message_count;
  ++message_count_;
  if (chunk_.size() >= options_.chunk_size_bytes) return flushChunk();
  return WriteStatus::kOk;
}

WriteStatus McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                              std::uint64_t publish_time_ns, std::string_view data) {
  return write(
      channel_id, sequence, log_time_ns, publish_time_ns,
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
}

WriteStatus McapWriter::flushChunk() {
  if (closed_ || out_->failed()) return status();
  if (chunk_.empty()) return WriteStatus::kOk;
  const std::span<const std::uint8_t> records = chunk_.bytes();
  Compression compression = options_.compression;
  std::span<const std::uint8_t> payload = records;
  if (compression != Compression::kNone) {
    const auto compressed = compressor_->compress(compression, records);
    // A library failure or an incompressible chunk: store the records as they are.
    if (compressed && compressed->size() < records.size()) {
      payload = *compressed;
    } else {
      compression = Compression::kNone;
    }
  }
  ChunkIndexRecord index;
  index.message_start_time = chunk_start_ns_;
  index.message_end_time = chunk_end_ns_;
  index.chunk_start_offset = out_->position();
  index.compression = std::string(compressionName(compression));
  index.compressed_size = payload.size();
  index.uncompressed_size = records.size();
  chunk_head_.clear();
  appendChunkPrefix(chunk_head_, ChunkHeader{chunk_start_ns_, chunk_end_ns_, records.size(),
                                             crc32Update(0, records), index.compression, payload.size()});
  index.chunk_length = chunk_head_.size() + payload.size();
  buildMessageIndexes(index);
  // One gather write: the chunk and its indexes reach the kernel together.
  if (!out_->write({chunk_head_.bytes(), payload, index_.bytes()})) return WriteStatus::kIoError;
  if (options_.sync && !out_->sync()) return WriteStatus::kIoError;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  return WriteStatus::kOk;
}

void McapWriter::buildMessageIndexes(ChunkIndexRecord& index) {
  index_.clear();
  const std::uint64_t first_index_offset = index.chunk_start_offset + index.chunk_length;
  for (ChannelState& channel : channels_) {
    auto& entries = channel.chunk_index;
    if (entries.empty()) continue;
    // Readers binary-search these by log time; messages written out of order are sorted here.
    const auto by_time = [](const auto& a, const auto& b) { return a.first < b.first; };
    if (!std::is_sorted(entries.begin(), entries.end(), by_time)) {
      std::stable_sort(entries.begin(), entries.end(), by_time);
    }
    index.message_index_offsets.emplace_back(channel.record.id, first_index_offset + index_.size());
    appendMessageIndex(index_, channel.record.id, entries);
    entries.clear();
  }
  index.message_index_length = index_.size();
}

WriteStatus McapWriter::close() {
  if (closed_) return close_status_;
  WriteStatus s = flushChunk();
  if (s == WriteStatus::kOk) {
    buildSummary(scratch_, out_->position(), out_->crc());
    if (!out_->write({scratch_.bytes()}) || (options_.sync && !out_->sync())) s = WriteStatus::kIoError;
  }
  if (!out_->close() && s == WriteStatus::kOk) s = WriteStatus::kIoError;
  closed_ = true;
  close_status_ = s;
  return s;
}

void McapWriter::buildSummary(RecordBuffer& out, std::uint64_t data_end_offset,
                              std::uint32_t data_crc) const {
  out.clear();
  appendDataEnd(out, data_crc);
  const std::size_t summary_begin = out.size();
  std::vector<Group> groups;
  appendGroup(out, data_end_offset, Opcode::kSchema, groups, [&] {
    for (const SchemaRecord& schema : schemas_) appendSchema(out, schema);
  });
  appendGroup(out, data_end_offset, Opcode::kChannel, groups, [&] {
    for (const ChannelState& channel : channels_) appendChannel(out, channel.record);
  });
  StatisticsRecord stats;
  stats.message_count = message_count_;
  stats.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats.metadata_count = static_cast<std::uint32_t>(metadata_indexes_.size());
  stats.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
  stats.message_start_time = start_ns_;
  stats.message_end_time = end_ns_;
  for (const ChannelState& channel : channels_) {
    stats.channel_message_counts.emplace_back(channel.record.id, channel.message_count);
  }
  appendGroup(out, data_end_offset, Opcode::kStatistics, groups, [&] { appendStatistics(out, stats); });
  appendGroup(out, data_end_offset, Opcode::kChunkIndex, groups, [&] {
    for (const ChunkIndexRecord& index : chunk_indexes_) appendChunkIndex(out, index);
  });
  appendGroup(out, data_end_offset, Opcode::kMetadataIndex, groups, [&] {
    for (const MetadataIndexRecord& index : metadata_indexes_) appendMetadataIndex(out, index);
  });
  const std::uint64_t summary_offset_start = data_end_offset + out.size();
  for (const Group& g : groups) appendSummaryOffset(out, g.opcode, g.start, g.length);
  appendFooterPrefix(out, data_end_offset + summary_begin, summary_offset_start);
  // The summary CRC runs from the first summary record through the footer's offset fields.
  out.u32(crc32Update(0, out.bytes().subspan(summary_begin)));
  out.raw(std::span<const std::uint8_t>(kMagic));
}

WriteStatus McapWriter::writeThrough(const RecordBuffer& records) {
  if (closed_ || out_->failed()) return status();
  return out_->write({records.bytes()}) ? WriteStatus::kOk : WriteStatus::kIoError;
}

WriteStatus McapWriter::status() const noexcept {
  if (out_->failed()) return WriteStatus::kIoError;
  return closed_ ? WriteStatus::kClosed : WriteStatus::kOk;
}

std::uint64_t McapWriter::bytesWritten() const noexcept {
  return out_->position();
}

const std::string& McapWriter::error() const noexcept {
  return out_->error();
}

}  // namespace aerobat::mcap
