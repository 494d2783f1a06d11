#pragma once
/// \file atomic_file.hpp
/// Output files written whole or not at all. Each file is written under a temporary name in
/// its own folder (created with O_EXCL | O_NOFOLLOW, so it never follows a link) and renamed
/// over the final name once every byte is written: a reader never sees half a file, a failed
/// write (disk full, a file-size limit) leaves no file, and a symbolic link planted at the
/// final name is replaced, never written through.
///
/// Threads: one object per thread.

#include <filesystem>
#include <ostream>
#include <sstream>
#include <string_view>

namespace aerobat::apps {

class AtomicFile {
 public:
  /// Create the temporary file next to `path`. Throws std::runtime_error naming `path` when
  /// its folder cannot hold it.
  explicit AtomicFile(std::filesystem::path path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where the content goes (held in memory until commit()).
  [[nodiscard]] std::ostream& stream() noexcept { return content_; }

  /// Write the content and rename the file into place. Throws std::runtime_error naming the
  /// path and the reason when a write, the close or the rename fails (the temporary file is
  /// removed then).
  void commit();

 private:
  void discard() noexcept;

  std::filesystem::path path_;
  std::filesystem::path tmp_;
  int fd_ = -1;
  std::ostringstream content_;
};

/// Write `bytes` to `path` through an AtomicFile.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace aerobat::apps
