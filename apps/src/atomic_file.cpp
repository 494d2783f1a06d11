#include "aerobat/apps/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace aerobat::apps {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write " + path.string() + ": " + what + ": " + std::strerror(err));
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  static std::atomic<unsigned> counter{0};
  const std::string stem = "." + path_.filename().string() + ".tmp" + std::to_string(::getpid()) + "_";
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    tmp_ = path_.parent_path() / (stem + std::to_string(counter++));
    // 0666 less the umask, as an ofstream would create it.
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) fail(path_, "cannot create a temporary file beside it", errno);
  }
  if (fd_ < 0) fail(path_, "cannot create a temporary file beside it", EEXIST);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
}

void AtomicFile::commit() {
  const std::string bytes = std::move(content_).str();
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      discard();
      fail(path_, "write failed after " + std::to_string(done) + " of " + std::to_string(bytes.size()) + " bytes",
           err);
    }
    done += static_cast<std::size_t>(n);
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail(path_, "close failed", err);
  }
  // rename() replaces whatever the final name is (a planted link included) without following it.
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail(path_, "rename into place failed", err);
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile f(path);
  f.stream() << bytes;
  f.commit();
}

}  // namespace aerobat::apps
