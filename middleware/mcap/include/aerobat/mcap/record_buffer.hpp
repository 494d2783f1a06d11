#pragma once
/// \file record_buffer.hpp
/// A growable byte buffer with MCAP's serialisation primitives (spec "Serialization"):
/// little-endian fixed-width integers, uint32-length-prefixed strings, and records framed as
/// <opcode uint8><content length uint64><content>, the length patched in when the record ends.
///
/// Threads: none of its own; one owner at a time.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace aerobat::mcap {

/// Bytes under construction: records appended in file order.
class RecordBuffer {
 public:
  /// Bytes of a record's framing (opcode + uint64 content length).
  static constexpr std::size_t kRecordPrefixBytes = 9;

  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { littleEndian(v); }
  void u32(std::uint32_t v) { littleEndian(v); }
  void u64(std::uint64_t v) { littleEndian(v); }
  /// Raw bytes, no length prefix (spec type "Bytes" at the end of a record).
  void raw(std::span<const std::uint8_t> data) { append(data.data(), data.size()); }
  void raw(std::string_view data) { append(data.data(), data.size()); }
  /// uint32 byte length, then the bytes (spec types "String" and "uint32 length-prefixed Bytes").
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s);
  }

  /// Writes the opcode and a placeholder length; returns the position to pass to endRecord().
  [[nodiscard]] std::size_t beginRecord(std::uint8_t opcode) {
    const std::size_t at = bytes_.size();
    u8(opcode);
    u64(0);
    return at;
  }
  /// Patches the content length of the record begun at `record_start`.
  void endRecord(std::size_t record_start) {
    patch<std::uint64_t>(record_start + 1, bytes_.size() - record_start - kRecordPrefixBytes);
  }
  /// Writes a placeholder uint32 byte length (spec "Array" and "Map"); returns its position.
  [[nodiscard]] std::size_t beginLength32() {
    const std::size_t at = bytes_.size();
    u32(0);
    return at;
  }
  /// Patches the uint32 byte length begun at `length_start` to cover what follows it.
  void endLength32(std::size_t length_start) {
    patch<std::uint32_t>(length_start, bytes_.size() - length_start - sizeof(std::uint32_t));
  }

  [[nodiscard]] std::size_t size() const noexcept { return bytes_.size(); }
  [[nodiscard]] bool empty() const noexcept { return bytes_.empty(); }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const noexcept { return bytes_; }
  /// Empties the buffer and keeps its capacity, so a reused buffer stops allocating.
  void clear() noexcept { bytes_.clear(); }
  void reserve(std::size_t capacity) { bytes_.reserve(capacity); }

 private:
  template <typename T>
  void littleEndian(T v) {
    std::uint8_t le[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) le[i] = static_cast<std::uint8_t>(v >> (8 * i));
    append(le, sizeof(T));
  }
  template <typename T>
  void patch(std::size_t at, std::uint64_t v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void append(const void* data, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    std::memcpy(bytes_.data() + at, data, n);
  }

  std::vector<std::uint8_t> bytes_;
};

}  // namespace aerobat::mcap
