#pragma once
/// \file append_file.hpp
/// A file that grows while a run flies: created (or emptied) with O_CREAT | O_TRUNC |
/// O_NOFOLLOW, so a symbolic link planted at its name is never written through (it is removed
/// and the file created in its place), and appended with write(2) of whole rows only. A write that fails part-way is cut back to the
/// last whole row, so the file always ends on a whole line.
///
/// Threads: one object per thread.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace aerobat::apps {

/// Create or empty `path` for writing (O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC,
/// mode 0644); a symbolic link planted at the name is removed and the file created in its
/// place. Returns the descriptor. Throws std::runtime_error naming `path` and the reason.
[[nodiscard]] int createOutputFile(const std::filesystem::path& path);

class AppendFile {
 public:
  /// Create or empty `path`. Throws std::runtime_error naming `path` and the reason.
  explicit AppendFile(std::filesystem::path path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  /// Append `rows` (whole lines). After a failure the file stays as it was before the call and
  /// every later append is ignored; error() says why.
  void append(std::string_view rows) noexcept;
  /// Close the file. Throws std::runtime_error naming the path when an append or the close
  /// failed.
  void close();

  /// Empty while every append succeeded.
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;  ///< bytes of whole rows written
  std::string error_;
};

}  // namespace aerobat::apps
