#include "aerobat/apps/topic_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aerobat/core/stats.hpp"

namespace aerobat::apps {

void TopicMeter::onSample(std::uint64_t seq, core::TimeNs t_publish_ns, core::TimeNs t_recv_ns) {
  if (received_ == 0) t_first_ns_ = t_recv_ns;
  t_last_ns_ = t_recv_ns;
  ++received_;
  ++window_count_;
  if (received_ == 1) {
    last_seq_ = seq;  // joined late or not: nothing before the first sample seen is a drop
  } else if (seq == 1 && last_seq_ > 1) {
    last_seq_ = 1;  // the publisher restarted
  } else if (seq > last_seq_) {
    dropped_ += seq - last_seq_ - 1;
    last_seq_ = seq;
  } else {
    ++out_of_order_;
  }
  if (t_publish_ns < t_join_ns_) return;  // history delivered on joining: its age, not a latency
  const core::TimeNs lat = t_recv_ns - t_publish_ns;
  window_latency_ns_.push_back(lat);
  if (all_latency_ns_.size() < kMaxLatencies) all_latency_ns_.push_back(lat);
}


double TopicMeter::latencyUs(double q, bool whole_run) const {
  return core::nearestRankPercentile(whole_run ? all_latency_ns_ : window_latency_ns_, q) / 1e3;
}

double TopicMeter::windowRateHz(double window_s) const noexcept {
  return window_s > 0.0 ? static_cast<double>(window_count_) / window_s : 0.0;
}

double TopicMeter::meanRateHz() const noexcept {
  if (received_ < 2 || t_last_ns_ <= t_first_ns_) return 0.0;
  return static_cast<double>(received_ - 1) / core::nsToSeconds(t_last_ns_ - t_first_ns_);
}

void TopicMeter::resetWindow() noexcept {
  window_count_ = 0;
  window_latency_ns_.clear();
}

}  // namespace aerobat::apps
