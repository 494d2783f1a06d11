#include "aerobat/control/policy_switcher.hpp"

#include <utility>

namespace aerobat::control {

void PolicySwitcher::offer(PolicyPtr policy) noexcept {
  if (!policy || !policy->valid()) return;
  if (count_ == kMaxWaiting) {  // the oldest waiting one would have started first
    waiting_[head_].reset();
    head_ = (head_ + 1) % kMaxWaiting;
    --count_;
  }
  waiting_[(head_ + count_) % kMaxWaiting] = std::move(policy);
  ++count_;
}

const TvlqrPolicy* PolicySwitcher::activeAt(core::TimeNs t_ns) noexcept {
  while (count_ > 0 && waiting_[head_]->tStartNs() <= t_ns) {
    active_ = std::move(waiting_[head_]);
    head_ = (head_ + 1) % kMaxWaiting;
    --count_;
  }
  return active_ && t_ns <= active_->tEndNs() ? active_.get() : nullptr;
}

}  // namespace aerobat::control
