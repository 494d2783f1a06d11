#include "aerobat/sim/pgm.hpp"

#include <cctype>
#include <fstream>
#include <iterator>
#include <sstream>

#include "aerobat/core/config.hpp"

namespace aerobat::sim {
namespace {

using core::ConfigError;

/// Cursor over the header and plain-text body of a PGM.
class PgmReader {
 public:
  PgmReader(const std::string& bytes, const std::string& origin) : bytes_(bytes), origin_(origin) {}

  [[noreturn]] void fail(const std::string& problem) const { throw ConfigError(origin_ + ": " + problem); }

  /// Skip whitespace and `#` comments (allowed anywhere between header tokens).
  void skipSpace() {
    while (pos_ < bytes_.size()) {
      const auto c = static_cast<unsigned char>(bytes_[pos_]);
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else if (std::isspace(c) != 0) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  /// Next unsigned decimal integer; `what` names it in the error.
  long readInt(const std::string& what) {
    skipSpace();
    if (pos_ >= bytes_.size()) fail("truncated: expected " + what + ", found end of file");
    if (std::isdigit(static_cast<unsigned char>(bytes_[pos_])) == 0) {
      fail("malformed: expected " + what + " (a non-negative integer), found '" + bytes_.substr(pos_, 1) + "'");
    }
    long v = 0;
    while (pos_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos_])) != 0) {
      v = v * 10 + (bytes_[pos_] - '0');
      if (v > 1'000'000'000L) fail(what + " is too large");
      ++pos_;
    }
    return v;
  }

  /// After maxval exactly one whitespace byte precedes the binary raster.
  void skipOneSpace() {
    if (pos_ >= bytes_.size() || std::isspace(static_cast<unsigned char>(bytes_[pos_])) == 0) {
      fail("malformed: expected one whitespace byte after maxval");
    }
    ++pos_;
  }

  void skip(std::size_t n) noexcept { pos_ += n; }
  [[nodiscard]] std::size_t pos() const noexcept { return pos_; }
  [[nodiscard]] std::size_t size() const noexcept { return bytes_.size(); }
  [[nodiscard]] unsigned char byte(std::size_t i) const { return static_cast<unsigned char>(bytes_[i]); }

 private:
  const std::string& bytes_;
  const std::string& origin_;
  std::size_t pos_ = 0;
};

/// Refuse a raster whose `need` bytes are not all in the file, before anything is allocated.
void requireBytes(const PgmReader& in, const PgmImage& img, std::size_t need, const char* what) {
  const std::size_t have = in.size() - in.pos();
  if (have < need) {
    std::ostringstream os;
    os << "truncated: " << img.width << "x" << img.height << " image needs " << what << need
       << " bytes of pixel data, file has " << have;
    in.fail(os.str());
  }
}

void readBinaryRaster(PgmReader& in, PgmImage& img, std::size_t count) {
  const std::size_t bytes_per_sample = img.maxval > 255 ? 2 : 1;
  requireBytes(in, img, count * bytes_per_sample, "");
  img.pixels.assign(count, 0);
  const std::size_t base = in.pos();
  for (std::size_t i = 0; i < count; ++i) {
    std::uint16_t v = 0;
    if (bytes_per_sample == 1) {
      v = in.byte(base + i);
    } else {  // 16-bit samples are big-endian
      v = static_cast<std::uint16_t>((in.byte(base + 2 * i) << 8) | in.byte(base + 2 * i + 1));
    }
    if (v > img.maxval) in.fail("malformed: pixel value " + std::to_string(v) + " exceeds maxval " + std::to_string(img.maxval));
    img.pixels[i] = v;
  }
}

void readPlainRaster(PgmReader& in, PgmImage& img, std::size_t count) {
  // Every sample is at least one digit, and samples are separated by whitespace.
  requireBytes(in, img, 2 * count - 1, "at least ");
  img.pixels.assign(count, 0);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const long v = in.readInt("pixel " + std::to_string(i) + " of " + std::to_string(img.pixels.size()));
    if (v > img.maxval) in.fail("malformed: pixel value " + std::to_string(v) + " exceeds maxval " + std::to_string(img.maxval));
    img.pixels[i] = static_cast<std::uint16_t>(v);
  }
}

}  // namespace

PgmImage parsePgm(const std::string& bytes, const std::string& origin) {
  PgmReader in(bytes, origin);
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    in.fail("not a PGM image (expected magic 'P5' or 'P2')");
  }
  const bool binary = bytes[1] == '5';
  in.skip(2);
  in.skipOneSpace();  // the magic number is followed by whitespace
  PgmImage img;
  const long w = in.readInt("width");
  const long h = in.readInt("height");
  const long maxval = in.readInt("maxval");
  if (w < 1 || h < 1 || w > 100'000 || h > 100'000) {
    in.fail("bad image size " + std::to_string(w) + "x" + std::to_string(h) + " (allowed: 1 to 100000 per side)");
  }
  if (maxval < 1 || maxval > 65535) in.fail("bad maxval " + std::to_string(maxval) + " (allowed: 1 to 65535)");
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.maxval = static_cast<int>(maxval);
  const std::size_t count = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (count > kMaxPgmPixels) {
    in.fail("image size " + std::to_string(w) + "x" + std::to_string(h) + " is " + std::to_string(count) +
            " pixels, more than a world image may have (" + std::to_string(kMaxPgmPixels) + ", 64 Mpixel)");
  }
  // The raster is checked against the bytes present before it is allocated: a short file
  // declaring a huge size costs nothing.
  if (binary) {
    in.skipOneSpace();
    readBinaryRaster(in, img, count);
  } else {
    readPlainRaster(in, img, count);
  }
  return img;
}

PgmImage readPgm(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(path.string() + ": image file not found");
  const auto file_bytes = std::filesystem::file_size(path, ec);
  if (!ec && file_bytes > kMaxPgmFileBytes) {
    throw ConfigError(path.string() + ": image file is " + std::to_string(file_bytes) +
                      " bytes, more than a world image may be (" + std::to_string(kMaxPgmFileBytes) +
                      " bytes, 256 MiB; a binary P5 image of the largest size fits)");
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ConfigError(path.string() + ": cannot open image file");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw ConfigError(path.string() + ": error reading image file");
  return parsePgm(bytes, path.string());
}

void writePgm(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& pixels) {
  if (width < 1 || height < 1 ||
      pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw ConfigError(path.string() + ": writePgm: pixel count does not match " + std::to_string(width) + "x" +
                      std::to_string(height));
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw ConfigError(path.string() + ": cannot open for writing");
  f << "P5\n" << width << " " << height << "\n255\n";
  f.write(reinterpret_cast<const char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  if (!f) throw ConfigError(path.string() + ": error writing image");
}

}  // namespace aerobat::sim
