#include "aerobat/middleware/cpu_latency_request.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace aerobat::middleware {

CpuLatencyRequest::CpuLatencyRequest(int max_latency_us) {
  const std::string prefix = "cpu_dma_latency " + std::to_string(max_latency_us) + " us: ";
  const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    text_ = prefix + "refused: " + strerrordesc_np(errno);
    return;
  }
  const std::int32_t value = max_latency_us;
  if (::write(fd, &value, sizeof(value)) != static_cast<ssize_t>(sizeof(value))) {
    text_ = prefix + "refused: " + strerrordesc_np(errno);
    ::close(fd);
    return;
  }
  fd_ = fd;
  text_ = prefix + "ok";
}

CpuLatencyRequest::~CpuLatencyRequest() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace aerobat::middleware
