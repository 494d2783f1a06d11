#pragma once
/// \file compression.hpp
/// The chunk compressions an MCAP file may name (spec: "well-known compression formats").

#include <cstdint>
#include <optional>
#include <string_view>

namespace aerobat::mcap {

/// How the records of a chunk are compressed. kLz4 is the LZ4 *frame* format, as MCAP requires.
enum class Compression : std::uint8_t { kNone, kZstd, kLz4 };

/// The Chunk record's `compression` string: "" (none), "zstd" or "lz4".
[[nodiscard]] std::string_view compressionName(Compression compression) noexcept;

/// "none", "zstd" or "lz4" (a configuration value) to the enum; nullopt for anything else.
[[nodiscard]] std::optional<Compression> parseCompression(std::string_view text) noexcept;

}  // namespace aerobat::mcap
