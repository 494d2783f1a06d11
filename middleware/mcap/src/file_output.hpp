#pragma once
/// \file file_output.hpp
/// The writer's file descriptor: every write(2)/writev(2) retried until all bytes are with the
/// kernel (short writes, EINTR), the file position counted and a running CRC-32 kept of every
/// byte written (MCAP's data section CRC). No user-space buffering: once write() returns true
/// the bytes survive the death of the process (not a power cut: that needs sync()).
///
/// Threads: one owner.

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>

namespace aerobat::mcap {

/// zlib's CRC-32 (the one MCAP specifies) of `bytes`, continuing from `crc` (0 to start).
[[nodiscard]] std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept;

/// An owned or borrowed POSIX file descriptor opened for writing.
class FileOutput {
 public:
  /// `owns_fd`: close(2) it in close() / the destructor.
  FileOutput(int fd, bool owns_fd) noexcept : fd_(fd), owns_fd_(owns_fd) {}
  ~FileOutput();
  FileOutput(const FileOutput&) = delete;
  FileOutput& operator=(const FileOutput&) = delete;

  /// Writes the parts in order as one gather write. False (and failed()) on an I/O error.
  [[nodiscard]] bool write(std::initializer_list<std::span<const std::uint8_t>> parts);
  /// fdatasync(2): the bytes written so far reach the device.
  [[nodiscard]] bool sync();
  /// Closes an owned descriptor (a borrowed one is left open). False if close(2) failed.
  [[nodiscard]] bool close();

  /// Bytes written so far (the offset of the next byte).
  [[nodiscard]] std::uint64_t position() const noexcept { return position_; }
  /// CRC-32 (zlib's, as MCAP specifies) of every byte written so far.
  [[nodiscard]] std::uint32_t crc() const noexcept { return crc_; }
  [[nodiscard]] bool failed() const noexcept { return !error_.empty(); }
  /// The first failure: the call and strerror, e.g. "write: No space left on device".
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  /// The errno of the first failure (0 if none or not from the OS).
  [[nodiscard]] int errorNumber() const noexcept { return errno_; }

 private:
  bool fail(const char* call);

  int fd_;
  bool owns_fd_;
  std::uint64_t position_ = 0;
  std::uint32_t crc_ = 0;
  std::string error_;
  int errno_ = 0;
};

}  // namespace aerobat::mcap
