#include "aerobat/apps/sim_faults.hpp"

#include <algorithm>
#include <limits>

namespace aerobat::apps {

using core::FaultKind;

SimFaults::SimFaults(const std::vector<core::FaultSpec>& faults) {
  for (const auto& f : faults) {
    Window w{.spec = f};
    switch (f.kind) {
      case FaultKind::kCameraBlackout:
      case FaultKind::kLidarDropout:
      case FaultKind::kFrameDelay: w.end_ns = f.endNs(); break;
      // Ended by their own condition (the corrupted sample, the stalled step) or the flight's end.
      case FaultKind::kImuSpike:
      case FaultKind::kSimStall:
      case FaultKind::kImuBiasStep: w.end_ns = std::numeric_limits<core::TimeNs>::max(); break;
      default: continue;  // not the sim's
    }
    windows_.push_back(w);
  }
  due_.reserve(8);
}

void SimFaults::advance(core::TimeNs t_ns, const Report& report) {
  for (Window& w : windows_) {
    if (w.active() && t_ns > w.t_started_ns) {
      const bool done = t_ns >= w.end_ns || (w.spec.kind == FaultKind::kImuSpike && w.spike_used) ||
                        w.spec.kind == FaultKind::kSimStall;
      if (done) {
        w.ended = true;
        report(w.spec, core::FaultPhase::kEnd, t_ns);
      }
    }
    if (w.t_started_ns < 0 && t_ns >= w.spec.at_ns) {
      w.t_started_ns = t_ns;
      report(w.spec, core::FaultPhase::kStart, t_ns);
    }
  }
}

void SimFaults::endAll(core::TimeNs t_ns, const Report& report) {
  for (Window& w : windows_) {
    if (!w.active()) continue;
    w.ended = true;
    report(w.spec, core::FaultPhase::kEnd, std::max(t_ns, w.t_started_ns));
  }
}

bool SimFaults::active(FaultKind k) const noexcept {
  return std::any_of(windows_.begin(), windows_.end(), [k](const Window& w) { return w.spec.kind == k && w.active(); });
}

void SimFaults::corruptImu(core::ImuSample& sample) {
  for (Window& w : windows_) {
    if (!w.active()) continue;
    const bool spike = w.spec.kind == FaultKind::kImuSpike && !w.spike_used;
    if (spike || w.spec.kind == FaultKind::kImuBiasStep) {
      sample.accel_B.array() += w.spec.accel_mps2;
      sample.gyro_B.array() += w.spec.gyro_rad_s;
      w.spike_used = w.spike_used || spike;
    }
  }
}

core::TimeNs SimFaults::frameDelayNs() const noexcept {
  core::TimeNs d = 0;
  for (const Window& w : windows_) {
    if (w.spec.kind == FaultKind::kFrameDelay && w.active()) d = std::max(d, w.spec.delay_ns);
  }
  return d;
}

void SimFaults::holdFrame(FramePtr frame, core::TimeNs t_due_ns) {
  // In due order (overlapping windows of different delays), sampling order among equals.
  const auto at = std::upper_bound(held_.begin(), held_.end(), t_due_ns,
                                   [](core::TimeNs t, const Held& h) { return t < h.t_due_ns; });
  held_.insert(at, Held{std::move(frame), t_due_ns});
}

const std::vector<FramePtr>& SimFaults::dueFrames(core::TimeNs t_ns) {
  due_.clear();
  while (!held_.empty() && held_.front().t_due_ns <= t_ns) {
    due_.push_back(std::move(held_.front().frame));
    held_.pop_front();
  }
  return due_;
}

FramePtr SimFaults::blackFrame(const core::StereoFrame& frame) {
  auto black = std::make_shared<core::StereoFrame>(frame);
  std::fill(black->left.pixels.begin(), black->left.pixels.end(), std::uint8_t{0});
  std::fill(black->right.pixels.begin(), black->right.pixels.end(), std::uint8_t{0});
  return black;
}

}  // namespace aerobat::apps
