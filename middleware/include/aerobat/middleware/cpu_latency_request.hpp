#pragma once
/// \file cpu_latency_request.hpp
/// Holds /dev/cpu_dma_latency at a target (PM QoS), as cyclictest does: while the request
/// is held the CPUs avoid idle states slower to leave than the target, which shortens
/// wake-up latency at release times. Tried and reported; a refusal means "continue without".
///
/// Threads: construct and destroy on one thread (the executor's run() thread).

#include <string>

namespace aerobat::middleware {

/// RAII request on /dev/cpu_dma_latency; released when destroyed.
class CpuLatencyRequest {
 public:
  /// Ask for at most `max_latency_us` (0: stay out of idle states entirely).
  explicit CpuLatencyRequest(int max_latency_us);
  ~CpuLatencyRequest();
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest(CpuLatencyRequest&&) = delete;
  CpuLatencyRequest& operator=(CpuLatencyRequest&&) = delete;

  [[nodiscard]] bool ok() const noexcept { return fd_ >= 0; }
  /// One line for the start-up print.
  [[nodiscard]] const std::string& text() const noexcept { return text_; }

 private:
  int fd_ = -1;
  std::string text_;
};

}  // namespace aerobat::middleware
