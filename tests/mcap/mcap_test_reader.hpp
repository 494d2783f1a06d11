#pragma once
/// \file mcap_test_reader.hpp
/// A small structural MCAP reader for the writer's tests, written from the specification and
/// sharing no code with aerobat::mcap (its own cursor, zlib's crc32, zstd/lz4 decompression).
/// It walks records by opcode and length, and streams a file the way a streaming reader does:
/// up to the first record that the file cuts short.

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace aerobat::mcap::test {

inline const std::vector<std::uint8_t> kMcapMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

inline std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::uint32_t zlibCrc(std::span<const std::uint8_t> bytes) {
  return static_cast<std::uint32_t>(::crc32(0, bytes.data(), static_cast<uInt>(bytes.size())));
}

/// Little-endian field reader over one record's content; throws past the end.
class Cursor {
 public:
  explicit Cursor(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::span<const std::uint8_t> take(std::uint64_t n) {
    if (n > bytes_.size() - at_) throw std::runtime_error("field runs past the record");
    const auto out = bytes_.subspan(at_, n);
    at_ += n;
    return out;
  }
  std::string string() {
    const auto s = take(u32());
    return {s.begin(), s.end()};
  }
  std::map<std::string, std::string> stringMap() {
    Cursor c(take(u32()));
    std::map<std::string, std::string> out;
    while (!c.atEnd()) {
      std::string key = c.string();
      out[key] = c.string();
    }
    return out;
  }
  std::vector<std::pair<std::uint16_t, std::uint64_t>> idMap() {
    Cursor c(take(u32()));
    std::vector<std::pair<std::uint16_t, std::uint64_t>> out;
    while (!c.atEnd()) {
      const std::uint16_t id = c.u16();
      out.emplace_back(id, c.u64());
    }
    return out;
  }
  std::span<const std::uint8_t> rest() { return take(bytes_.size() - at_); }
  bool atEnd() const { return at_ == bytes_.size(); }

 private:
  std::uint64_t le(int n) {
    const auto b = take(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | b[static_cast<std::size_t>(i)];
    return v;
  }
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

/// One record: its opcode, the file (or chunk) offset of its opcode byte, and its content.
struct RawRecord {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;
  std::span<const std::uint8_t> content;
  std::uint64_t length() const { return 9 + content.size(); }
};

/// Records of bytes[from, to) in order; `cut` says the last record ran past `to`.
struct Walk {
  std::vector<RawRecord> records;
  std::uint64_t end = 0;  // offset after the last whole record
  bool cut = false;
};

inline Walk walkRecords(std::span<const std::uint8_t> bytes, std::uint64_t from, std::uint64_t to) {
  Walk walk;
  std::uint64_t at = from;
  while (at < to) {
    if (to - at < 9) {
      walk.cut = true;
      break;
    }
    std::uint64_t length = 0;
    for (int i = 8; i >= 1; --i) length = (length << 8) | bytes[at + static_cast<std::uint64_t>(i)];
    if (length > to - at - 9) {
      walk.cut = true;
      break;
    }
    walk.records.push_back(RawRecord{bytes[at], at, bytes.subspan(at + 9, length)});
    at += 9 + length;
  }
  walk.end = at;
  return walk;
}

inline std::vector<std::uint8_t> decompress(const std::string& compression, std::span<const std::uint8_t> in,
                                            std::uint64_t size) {
  std::vector<std::uint8_t> out(size);
  if (compression.empty()) return {in.begin(), in.end()};
  if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n) || n != size) throw std::runtime_error("zstd chunk does not decompress");
    return out;
  }
  if (compression == "lz4") {
    LZ4F_dctx* dctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)))
      throw std::runtime_error("lz4 ctx");
    std::size_t out_size = out.size();
    std::size_t in_size = in.size();
    const std::size_t r = LZ4F_decompress(dctx, out.data(), &out_size, in.data(), &in_size, nullptr);
    LZ4F_freeDecompressionContext(dctx);
    if (LZ4F_isError(r) || r != 0 || out_size != size || in_size != in.size()) {
      throw std::runtime_error("lz4 chunk does not decompress to one whole frame");
    }
    return out;
  }
  throw std::runtime_error("unknown compression '" + compression + "'");
}

/// A Message record's fields.
struct TestMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::string data;
};

inline TestMessage parseMessage(std::span<const std::uint8_t> content) {
  Cursor c(content);
  TestMessage m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  const auto data = c.rest();
  m.data.assign(data.begin(), data.end());
  return m;
}

/// A decoded Chunk record: its fields and its decompressed records (CRC checked).
struct TestChunk {
  std::uint64_t start = 0;
  std::uint64_t end = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t crc = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::vector<std::uint8_t> records;
};

inline TestChunk parseChunk(std::span<const std::uint8_t> content) {
  Cursor c(content);
  TestChunk chunk;
  chunk.start = c.u64();
  chunk.end = c.u64();
  chunk.uncompressed_size = c.u64();
  chunk.crc = c.u32();
  chunk.compression = c.string();
  const auto payload = c.take(c.u64());
  chunk.compressed_size = payload.size();
  if (!c.atEnd()) throw std::runtime_error("bytes after a chunk's records");
  chunk.records = decompress(chunk.compression, payload, chunk.uncompressed_size);
  if (chunk.crc != 0 && zlibCrc(chunk.records) != chunk.crc) throw std::runtime_error("chunk CRC mismatch");
  return chunk;
}

/// What a streaming read of a (possibly truncated) file yields.
struct StreamRead {
  std::map<std::uint16_t, std::string> schemas;   // id -> name
  std::map<std::uint16_t, std::string> channels;  // id -> topic
  std::vector<TestMessage> messages;              // file order
  bool reached_footer = false;                    // false: the file was cut short
};

/// Reads from the leading magic on, through chunks, until the footer or the first cut record.
/// Throws on anything malformed before the cut (bad magic, CRC, a message before its channel).
inline StreamRead streamRead(std::span<const std::uint8_t> file) {
  if (file.size() < 8 || !std::equal(kMcapMagic.begin(), kMcapMagic.end(), file.begin())) {
    throw std::runtime_error("no leading magic");
  }
  StreamRead out;
  const auto take = [&](const RawRecord& r) {
    Cursor c(r.content);
    if (r.opcode == 0x03) {
      const std::uint16_t id = c.u16();
      out.schemas[id] = c.string();
    } else if (r.opcode == 0x04) {
      const std::uint16_t id = c.u16();
      const std::uint16_t schema = c.u16();
      if (schema != 0 && !out.schemas.contains(schema)) throw std::runtime_error("channel before its schema");
      out.channels[id] = c.string();
    } else if (r.opcode == 0x05) {
      TestMessage m = parseMessage(r.content);
      if (!out.channels.contains(m.channel_id)) throw std::runtime_error("message before its channel");
      out.messages.push_back(std::move(m));
    }
  };
  const Walk walk = walkRecords(file, 8, file.size());
  for (const RawRecord& r : walk.records) {
    if (r.opcode == 0x02) {
      out.reached_footer = true;
      break;
    }
    if (r.opcode == 0x06) {
      const TestChunk chunk = parseChunk(r.content);
      const Walk inner = walkRecords(chunk.records, 0, chunk.records.size());
      if (inner.cut) throw std::runtime_error("a chunk's records do not end on a record");
      for (const RawRecord& ir : inner.records) take(ir);
    } else {
      take(r);
    }
  }
  return out;
}

}  // namespace aerobat::mcap::test
