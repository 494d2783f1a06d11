#include "aerobat/apps/pose_history.hpp"

namespace aerobat::apps {

void PoseHistory::add(const core::StateVector& x, core::TimeNs t_sample_ns) noexcept {
  if (size_ > 0 && t_sample_ns <= newest(0).t_ns) return;
  ring_[head_] = Entry{x, t_sample_ns};
  head_ = (head_ + 1) % kCapacity;
  if (size_ < kCapacity) ++size_;
}

core::PoseYaw PoseHistory::poseAt(core::TimeNs t_sample_ns) const noexcept {
  std::size_t i = 0;
  // On time (at or after the estimate before the newest): from the newest, as ever.
  if (size_ >= 2 && t_sample_ns < newest(1).t_ns) {
    // Late: the newest estimate at or before the sample time (else the oldest kept).
    i = 1;
    while (i + 1 < size_ && newest(i).t_ns > t_sample_ns) ++i;
  }
  const Entry& e = newest(i);
  return core::extrapolatePose(e.x, core::nsToSeconds(t_sample_ns - e.t_ns));
}

}  // namespace aerobat::apps
