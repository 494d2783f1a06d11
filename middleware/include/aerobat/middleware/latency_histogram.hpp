#pragma once
/// \file latency_histogram.hpp
/// Fixed-memory log-linear histogram of durations (HdrHistogram-style): exact below 64 ns,
/// then 32 linear sub-buckets per power of two, so a bucket is at most 1/32 (3.1 %) of its
/// value wide and a percentile reported at the bucket midpoint is within 1.6 %. Covers
/// 0 .. 10 s (values above saturate into the last bucket); 934 buckets, 7.5 kB, no
/// allocation.
///
/// Threads: record() from one writer thread only (the task's executor thread); every other
/// method from any thread, lock-free (relaxed atomics). A reader running concurrently with
/// the writer sees each bucket exactly but possibly not the very latest record in all of
/// them, which is fine for monitoring.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "aerobat/core/time.hpp"

namespace aerobat::middleware {

/// Log-linear bucket layout: values below 64 ns have their own bucket; above, bucket
/// (shift, sub) holds [sub << shift, (sub + 1) << shift) with sub in [32, 64).
namespace latency_buckets {
inline constexpr int kSubBits = 5;
inline constexpr std::size_t kSub = std::size_t{1} << kSubBits;

/// Bucket of value `v` >= 0.
constexpr std::size_t index(core::TimeNs v) noexcept {
  const auto u = static_cast<std::uint64_t>(v);
  const int msb = 63 - __builtin_clzll(u | 1U);
  const int shift = msb > kSubBits ? msb - kSubBits : 0;
  return (static_cast<std::size_t>(shift) << kSubBits) + static_cast<std::size_t>(u >> shift);
}
/// Smallest value in bucket `i`.
constexpr core::TimeNs lowNs(std::size_t i) noexcept {
  if (i < 2 * kSub) return static_cast<core::TimeNs>(i);
  const std::size_t shift = i / kSub - 1;
  return static_cast<core::TimeNs>((i - shift * kSub) << shift);
}
/// Width of bucket `i`.
constexpr core::TimeNs widthNs(std::size_t i) noexcept {
  return i < 2 * kSub ? 1 : static_cast<core::TimeNs>(std::size_t{1} << (i / kSub - 1));
}
}  // namespace latency_buckets

/// Single-writer, many-reader duration histogram (ns).
class LatencyHistogram {
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  static_assert(std::atomic<core::TimeNs>::is_always_lock_free);

 public:
  static constexpr core::TimeNs kMaxNs = 10 * core::kNsPerSec;  ///< largest distinguished value

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;
  LatencyHistogram(LatencyHistogram&&) = delete;
  LatencyHistogram& operator=(LatencyHistogram&&) = delete;

  /// Writer thread. Negative values count as 0, values above kMaxNs as kMaxNs.
  void record(core::TimeNs value_ns) noexcept {
    const core::TimeNs v = value_ns < 0 ? 0 : (value_ns > kMaxNs ? kMaxNs : value_ns);
    // Single writer: plain load + store instead of a locked read-modify-write.
    auto& bucket = buckets_[bucketIndex(v)];
    bucket.store(bucket.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    if (v > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(v, std::memory_order_relaxed);
  }

  /// Any thread. Number of recorded values.
  [[nodiscard]] std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  /// Any thread. Largest recorded value (exact, after clamping), 0 when empty.
  [[nodiscard]] core::TimeNs maxNs() const noexcept { return max_ns_.load(std::memory_order_relaxed); }
  /// Any thread. The value at quantile `q` in [0, 1] (bucket midpoint, capped at maxNs()),
  /// 0 when empty.
  [[nodiscard]] core::TimeNs percentileNs(double q) const noexcept;

  /// Any thread. Number of values recorded in bucket `i` (< kBucketCount), for plots.
  [[nodiscard]] std::uint64_t bucketCount(std::size_t i) const noexcept {
    return buckets_[i].load(std::memory_order_relaxed);
  }

  /// Bucket layout (latency_buckets below), public for tests.
  static constexpr std::size_t bucketIndex(core::TimeNs v) noexcept { return latency_buckets::index(v); }
  static constexpr core::TimeNs bucketLowNs(std::size_t i) noexcept { return latency_buckets::lowNs(i); }
  static constexpr core::TimeNs bucketWidthNs(std::size_t i) noexcept { return latency_buckets::widthNs(i); }
  static constexpr std::size_t kBucketCount = latency_buckets::index(kMaxNs) + 1;

 private:
  std::array<std::atomic<std::uint64_t>, kBucketCount> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<core::TimeNs> max_ns_{0};
};

static_assert(LatencyHistogram::bucketLowNs(LatencyHistogram::bucketIndex(1'000'000)) <= 1'000'000);
static_assert(LatencyHistogram::kBucketCount < 1024, "the histogram is meant to stay small");

}  // namespace aerobat::middleware
