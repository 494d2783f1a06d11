#include "aerobat/mcap/compression.hpp"

namespace aerobat::mcap {

std::string_view compressionName(Compression compression) noexcept {
  switch (compression) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      break;
  }
  return "";
}

std::optional<Compression> parseCompression(std::string_view text) noexcept {
  if (text == "none") return Compression::kNone;
  if (text == "zstd") return Compression::kZstd;
  if (text == "lz4") return Compression::kLz4;
  return std::nullopt;
}

}  // namespace aerobat::mcap
