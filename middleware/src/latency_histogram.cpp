#include "aerobat/middleware/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace aerobat::middleware {

core::TimeNs LatencyHistogram::percentileNs(double q) const noexcept {
  // Sum the buckets themselves rather than trusting count_: a concurrent writer may have
  // updated one and not yet the other.
  std::uint64_t total = 0;
  for (const auto& b : buckets_) total += b.load(std::memory_order_relaxed);
  if (total == 0) return 0;
  const double clamped = std::clamp(q, 0.0, 1.0);
  const auto rank =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(total))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBucketCount; ++i) {
    seen += buckets_[i].load(std::memory_order_relaxed);
    if (seen >= rank) {
      const core::TimeNs mid = bucketLowNs(i) + (bucketWidthNs(i) - 1) / 2;
      return std::min(mid, maxNs());
    }
  }
  return maxNs();
}

}  // namespace aerobat::middleware
