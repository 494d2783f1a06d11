#include "file_output.hpp"

#include <sys/uio.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <limits>

namespace aerobat::mcap {

std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept {
  // zlib takes uInt lengths: feed it in pieces it can count.
  constexpr std::size_t kMax = std::numeric_limits<uInt>::max();
  for (std::size_t at = 0; at < bytes.size(); at += kMax) {
    const std::size_t n = std::min(kMax, bytes.size() - at);
    crc = static_cast<std::uint32_t>(::crc32(crc, bytes.data() + at, static_cast<uInt>(n)));
  }
  return crc;
}

FileOutput::~FileOutput() {
  (void)close();
}

bool FileOutput::write(std::initializer_list<std::span<const std::uint8_t>> parts) {
  if (failed() || fd_ < 0) return false;
  std::array<iovec, 8> iov{};
  std::size_t count = 0;
  std::size_t total = 0;
  for (const auto& part : parts) {
    if (part.empty()) continue;
    if (count == iov.size()) {
      if (error_.empty()) error_ = "write: more than 8 parts in one call";
      return false;
    }
    iov[count++] = iovec{const_cast<std::uint8_t*>(part.data()), part.size()};
    total += part.size();
    crc_ = crc32Update(crc_, part);
  }
  std::size_t first = 0;
  std::size_t left = total;
  while (left > 0) {
    const ssize_t n = ::writev(fd_, iov.data() + first, static_cast<int>(count - first));
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write");
    }
    // Skip what the kernel took; resume inside a part after a short write.
    auto done = static_cast<std::size_t>(n);
    left -= done;
    while (first < count && done >= iov[first].iov_len) done -= iov[first++].iov_len;
    if (first < count) {
      iov[first].iov_base = static_cast<std::uint8_t*>(iov[first].iov_base) + done;
      iov[first].iov_len -= done;
    }
  }
  position_ += total;
  return true;
}

bool FileOutput::sync() {
  if (failed() || fd_ < 0) return false;
  return ::fdatasync(fd_) == 0 || fail("fdatasync");
}

bool FileOutput::close() {
  if (fd_ < 0) return !failed();
  const int fd = fd_;
  fd_ = -1;
  if (!owns_fd_) return !failed();
  return ::close(fd) == 0 || fail("close");
}

bool FileOutput::fail(const char* call) {
  if (error_.empty()) {
    errno_ = errno;
    error_ = std::string(call) + ": " + std::strerror(errno_);
  }
  return false;
}

}  // namespace aerobat::mcap
