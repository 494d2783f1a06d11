#pragma once
/// \file pgm.hpp
/// Netpbm greyscale images (PGM), the image format of ROS map_server worlds. Parsed by hand so
/// that sim needs no image library: binary P5 (8 or 16 bit) and plain-text P2, with `#`
/// comments in the header.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace aerobat::sim {

/// Largest image a world may use, pixels (64 Mpixel: an 819 m square at 0.1 m). Checked from
/// the header, before any pixel memory is allocated.
inline constexpr std::size_t kMaxPgmPixels = std::size_t{64} * 1024 * 1024;
/// Largest PGM file read, bytes (256 MiB: a 16-bit binary P5 of kMaxPgmPixels with room for
/// its header). Checked before the file is read.
inline constexpr std::uintmax_t kMaxPgmFileBytes = std::uintmax_t{256} * 1024 * 1024;

/// A greyscale image as read from a PGM file. Row 0 is the top row of the picture.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 255;                   ///< largest possible sample value (1 .. 65535)
  std::vector<std::uint16_t> pixels;  ///< row-major, width * height samples in [0, maxval]

  [[nodiscard]] std::uint16_t at(int row, int col) const noexcept {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/// Read a P5 or P2 PGM. Throws core::ConfigError naming the file for a missing or unreadable
/// file, a file or image larger than kMaxPgmFileBytes / kMaxPgmPixels, a bad header (magic,
/// size, maxval) or truncated / malformed pixel data.
[[nodiscard]] PgmImage readPgm(const std::filesystem::path& path);

/// Parse PGM bytes; `origin` names the source in error messages.
[[nodiscard]] PgmImage parsePgm(const std::string& bytes, const std::string& origin);

/// Write an 8-bit binary PGM (P5). `pixels` is row-major, row 0 at the top. Throws
/// core::ConfigError when the file cannot be written. For tests, worlds and debug images.
void writePgm(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& pixels);

}  // namespace aerobat::sim
