#include "aerobat/apps/append_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace aerobat::apps {

int createOutputFile(const std::filesystem::path& path) {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(path.c_str(), kFlags, 0644);
  if (fd < 0 && errno == ELOOP && ::unlink(path.c_str()) == 0) {
    fd = ::open(path.c_str(), kFlags, 0644);  // a planted link is removed, never followed
  }
  if (fd < 0) throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  return fd;
}

AppendFile::AppendFile(std::filesystem::path path) : path_(std::move(path)), fd_(createOutputFile(path_)) {}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(std::string_view rows) noexcept {
  if (fd_ < 0 || !error_.empty()) return;
  std::size_t done = 0;
  while (done < rows.size()) {
    const ssize_t n = ::write(fd_, rows.data() + done, rows.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = "cannot write " + path_.string() + ": " + (n < 0 ? std::strerror(errno) : "no space written");
      // Back to the last whole row, so a reader never sees half of one.
      if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) error_ += " (and cannot cut it back to whole rows)";
      return;
    }
    done += static_cast<std::size_t>(n);
  }
  size_ += rows.size();
}

void AppendFile::close() {
  if (fd_ < 0) return;
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0 && error_.empty()) error_ = "cannot close " + path_.string() + ": " + std::strerror(errno);
  if (!error_.empty()) throw std::runtime_error(error_);
}

}  // namespace aerobat::apps
