#pragma once
/// \file wall_clock.hpp
/// The clock handed to an algorithm that keeps a real-time budget (STYLE.md: agilib's clock
/// passed in). The planner's wall-clock caps (RRT time cap, transcription solve cap, the
/// best-of-N tree budget) and its per-phase timings read only a clock given with the request,
/// never the system clock, so a run that passes none (lockstep) cannot depend on the
/// machine's speed. middleware::MonotonicClock implements it; tests pass fakes.

#include "aerobat/core/time.hpp"

namespace aerobat::core {

/// Source of monotonic time for budgets and timings.
class WallClock {
 public:
  virtual ~WallClock() = default;
  /// Monotonic time in ns (any origin: only differences are used). Any thread that may call
  /// the algorithm holding the clock.
  [[nodiscard]] virtual TimeNs nowNs() const noexcept = 0;
};

/// Milliseconds on `clock` since `t0_ns` (a reading of the same clock), computed as
/// std::chrono::duration<double, std::milli> does.
[[nodiscard]] inline double msSince(const WallClock& clock, TimeNs t0_ns) noexcept {
  return static_cast<double>(clock.nowNs() - t0_ns) / static_cast<double>(kNsPerMs);
}

}  // namespace aerobat::core
