#pragma once
/// \file chunk_compressor.hpp
/// Compresses a chunk's records with zstd or LZ4 (frame format), reusing one zstd context and
/// one output buffer, so that a writer in steady state allocates nothing per chunk.
///
/// Threads: one owner (the McapWriter's thread).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "aerobat/mcap/compression.hpp"

struct ZSTD_CCtx_s;

namespace aerobat::mcap {

/// zstd/LZ4 chunk compression.
class ChunkCompressor {
 public:
  /// `zstd_level`: zstd's level (1 fastest .. 19; 3 is zstd's own default).
  explicit ChunkCompressor(int zstd_level);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;

  /// The compressed bytes of `input` (valid until the next call), or nullopt if the library
  /// failed or `compression` is kNone.
  [[nodiscard]] std::optional<std::span<const std::uint8_t>> compress(Compression compression,
                                                                      std::span<const std::uint8_t> input);

 private:
  [[nodiscard]] std::optional<std::size_t> zstd(std::span<const std::uint8_t> input);
  [[nodiscard]] std::optional<std::size_t> lz4(std::span<const std::uint8_t> input);

  int zstd_level_;
  ZSTD_CCtx_s* zstd_ = nullptr;  // created on first use
  std::vector<std::uint8_t> out_;
};

}  // namespace aerobat::mcap
