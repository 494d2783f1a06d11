#include "aerobat/apps/topic_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {
double percentileUs(std::vector<core::TimeNs> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<double>(v[k]) / 1e3;
}
}  // namespace

double TopicMeter::latencyUs(double q, bool whole_run) const {
  return percentileUs(whole_run ? all_latency_ns_ : window_latency_ns_, q);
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
