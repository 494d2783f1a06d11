#pragma once
/// \file pose_history.hpp
/// The sensor pose of a measurement from the estimates a task has read (the mapping task's):
/// the newest estimate extrapolated to the measurement's sample time (core::extrapolatePose)
/// for a measurement at or after the estimate read before it — what every on-time scan and
/// frame is — and, for a measurement older than that (a late frame, e.g. a frame_delay fault),
/// the newest estimate read at or before its sample time moved forward to it, instead of the
/// newest one moved back by the whole delay. A plain class, time passed in.
///
/// Threads: the owning task's thread only.

#include <array>
#include <cstddef>

#include "aerobat/core/pose_extrapolation.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::apps {

class PoseHistory {
 public:
  /// Estimates kept (at the mapping task's 20 Hz: 0.8 s).
  static constexpr std::size_t kCapacity = 16;

  /// Record the estimate `x` of sample time `t_sample_ns` (newer than the last one added;
  /// an estimate that is not is ignored).
  void add(const core::StateVector& x, core::TimeNs t_sample_ns) noexcept;
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// The pose at `t_sample_ns` (see the file comment). Needs !empty().
  [[nodiscard]] core::PoseYaw poseAt(core::TimeNs t_sample_ns) const noexcept;

 private:
  struct Entry {
    core::StateVector x;
    core::TimeNs t_ns = 0;
  };
  /// The i-th newest entry (0: the newest).
  [[nodiscard]] const Entry& newest(std::size_t i) const noexcept {
    return ring_[(head_ + kCapacity - 1 - i) % kCapacity];
  }
  std::array<Entry, kCapacity> ring_{};
  std::size_t head_ = 0;  ///< next slot to write
  std::size_t size_ = 0;
};

}  // namespace aerobat::apps
