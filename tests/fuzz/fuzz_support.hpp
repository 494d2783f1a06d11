#pragma once
/// \file fuzz_support.hpp
/// What the fuzz targets (tests/fuzz/*_fuzz.cpp) share: the source tree, a private scratch
/// folder for the files an input becomes, and splitting an input into its parts. Compiled
/// into the libFuzzer binaries (preset `fuzz`) and into the replay tests (preset `release`).

#include <cstdint>
#include <cstdio>
#include <exception>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace aerobat::fuzz {

/// The source tree: $AEROBAT_SOURCE_DIR (set by ctest), else the tree this was built from.
inline std::filesystem::path sourceDir() {
  if (const char* env = std::getenv("AEROBAT_SOURCE_DIR"); env != nullptr && *env != '\0') return env;
  return AEROBAT_FUZZ_SOURCE_DIR;
}

/// A fresh folder under the temporary directory, removed when the process ends normally.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "aerobat-fuzz-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

/// Replace `path` with exactly `bytes`.
inline void writeFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

/// `text` cut at every byte that is one of `separators`; one trailing separator ends the
/// last part rather than starting an empty one ("a\nb\n" is {"a", "b"}).
inline std::vector<std::string> splitAt(std::string_view text, std::string_view separators) {
  std::vector<std::string> parts;
  if (text.empty()) return parts;
  if (separators.find(text.back()) != std::string_view::npos) text.remove_suffix(1);
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find_first_of(separators, start);
    parts.emplace_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

/// An input refused with a core::ConfigError: what bad input must get. With
/// AEROBAT_FUZZ_VERBOSE set, the message goes to stderr (to see what a corpus exercises).
inline void refused(const std::exception& e) {
  static const bool verbose = std::getenv("AEROBAT_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "refused: %s\n", e.what());
}

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace aerobat::fuzz
