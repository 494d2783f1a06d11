#pragma once
/// \file policy_switcher.hpp
/// Hand-over between TVLQR policies (thesis §4.4). Policies that arrive before their start
/// time wait in a short queue in arrival order (start times increase): in real time the
/// planner publishes a plan milliseconds after its release, with a start time up to latency +
/// one knot interval later, so the next plan can arrive before the previous one has started;
/// a single "next" slot would let it displace the one whose start is due first (and, cycle
/// after cycle, let the active policy run out). At each step the newest waiting policy whose
/// start has come becomes the active one.
///
/// Threads: one thread (the control task's); no allocation (a fixed ring of shared pointers).

#include <array>
#include <cstddef>
#include <memory>

#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::control {

class PolicySwitcher {
 public:
  using PolicyPtr = std::shared_ptr<const TvlqrPolicy>;
  /// Policies received but not started that the switcher keeps; a further one drops the oldest.
  static constexpr std::size_t kMaxWaiting = 4;

  /// A newly received policy (ignored unless valid()).
  void offer(PolicyPtr policy) noexcept;
  /// Start every waiting policy whose start time is ≤ t_ns (the latest started one wins) and
  /// return the active policy if it still covers t_ns, else null.
  [[nodiscard]] const TvlqrPolicy* activeAt(core::TimeNs t_ns) noexcept;
  /// Whether any policy has been active (a hold after one is a "no policy" event).
  [[nodiscard]] bool hadActive() const noexcept { return active_ != nullptr; }
  /// The policy active last (it may have run out), or null.
  [[nodiscard]] const TvlqrPolicy* lastActive() const noexcept { return active_.get(); }
  [[nodiscard]] std::size_t waiting() const noexcept { return count_; }

 private:
  std::array<PolicyPtr, kMaxWaiting> waiting_{};
  std::size_t head_ = 0, count_ = 0;
  PolicyPtr active_;
};

}  // namespace aerobat::control
