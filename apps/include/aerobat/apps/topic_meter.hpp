#pragma once
/// \file topic_meter.hpp
/// What `aerobat monitor` measures on one topic: samples received, rate, publish->receive
/// latency (receive time minus the sample's t_publish, both CLOCK_MONOTONIC of this host) and
/// samples dropped between writer and reader (gaps in the per-topic seq). A plain class fed
/// with numbers (no DDS), so it is unit-testable.
///
/// A monitor may join a run late: drops are counted from the first seq it receives (the
/// samples before it went by before it listened), and a sample published before the join
/// time — the history a transient-local topic such as aerobat/map hands a late joiner — is
/// counted as received but is no latency (its age is not a delivery time).
///
/// Threads: one thread (the monitor's).

#include <cstdint>
#include <vector>

#include "aerobat/core/time.hpp"

namespace aerobat::apps {

class TopicMeter {
 public:
  /// Latencies kept for the whole-run percentiles (older ones are dropped beyond this).
  static constexpr std::size_t kMaxLatencies = 1'000'000;

  /// `t_join_ns`: when the monitor started listening (CLOCK_MONOTONIC, as t_publish).
  explicit TopicMeter(core::TimeNs t_join_ns = 0) noexcept : t_join_ns_(t_join_ns) {}

  /// One sample with sequence number `seq` (from 1), published at `t_publish_ns`, received at
  /// `t_recv_ns`. A seq below or equal to the last one counts as out of order / duplicate
  /// (a restarted publisher starts again at 1: the gap accounting restarts with it). The
  /// latency of a sample published before the join time is not recorded.
  void onSample(std::uint64_t seq, core::TimeNs t_publish_ns, core::TimeNs t_recv_ns);

  /// Latency percentile `q` in [0, 1] over the samples since the last window reset, µs
  /// (NaN when there were none); whole run when `whole_run` is true.
  [[nodiscard]] double latencyUs(double q, bool whole_run) const;
  /// Samples per second in the current window (`window_s` long).
  [[nodiscard]] double windowRateHz(double window_s) const noexcept;
  /// Mean rate between the first and the last sample received, Hz (0 with < 2 samples).
  [[nodiscard]] double meanRateHz() const noexcept;
  /// Start a new window (rate, latency).
  void resetWindow() noexcept;

  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }
  [[nodiscard]] std::uint64_t outOfOrder() const noexcept { return out_of_order_; }
  [[nodiscard]] std::uint64_t lastSeq() const noexcept { return last_seq_; }

 private:
  core::TimeNs t_join_ns_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t out_of_order_ = 0;
  std::uint64_t last_seq_ = 0;
  core::TimeNs t_first_ns_ = 0, t_last_ns_ = 0;
  std::uint64_t window_count_ = 0;
  std::vector<core::TimeNs> window_latency_ns_;
  std::vector<core::TimeNs> all_latency_ns_;
};

}  // namespace aerobat::apps
