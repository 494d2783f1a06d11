#include "chunk_compressor.hpp"

#include <lz4frame.h>
#include <zstd.h>

namespace aerobat::mcap {

ChunkCompressor::ChunkCompressor(int zstd_level) : zstd_level_(zstd_level) {}

ChunkCompressor::~ChunkCompressor() {
  ZSTD_freeCCtx(zstd_);
}

std::optional<std::span<const std::uint8_t>> ChunkCompressor::compress(Compression compression,
                                                                       std::span<const std::uint8_t> input) {
  std::optional<std::size_t> size;
  if (compression == Compression::kZstd) {
    size = zstd(input);
  } else if (compression == Compression::kLz4) {
    size = lz4(input);
  }
  if (!size) return std::nullopt;
  return std::span<const std::uint8_t>(out_.data(), *size);
}

std::optional<std::size_t> ChunkCompressor::zstd(std::span<const std::uint8_t> input) {
  if (zstd_ == nullptr) zstd_ = ZSTD_createCCtx();
  if (zstd_ == nullptr) return std::nullopt;
  out_.resize(ZSTD_compressBound(input.size()));
  // ZSTD_compressCCtx records the content size in the frame header, which readers may use.
  const std::size_t n =
      ZSTD_compressCCtx(zstd_, out_.data(), out_.size(), input.data(), input.size(), zstd_level_);
  if (ZSTD_isError(n)) return std::nullopt;
  return n;
}

std::optional<std::size_t> ChunkCompressor::lz4(std::span<const std::uint8_t> input) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = input.size();
  out_.resize(LZ4F_compressFrameBound(input.size(), &prefs));
  const std::size_t n = LZ4F_compressFrame(out_.data(), out_.size(), input.data(), input.size(), &prefs);
  if (LZ4F_isError(n)) return std::nullopt;
  return n;
}

}  // namespace aerobat::mcap
