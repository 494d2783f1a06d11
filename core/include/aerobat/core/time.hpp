#pragma once
/// \file time.hpp
/// Monotonic time as int64 nanoseconds, the one time type of the stack (DESIGN.md §3).
/// Algorithms get time passed in; only middleware clocks read the system clock.

#include <cstdint>

namespace aerobat::core {

/// Monotonic nanoseconds. Signed so that differences are plain subtractions.
using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerUs = 1'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;
inline constexpr TimeNs kNsPerSec = 1'000'000'000;

/// Seconds to nanoseconds, rounded to the nearest nanosecond.
constexpr TimeNs secondsToNs(double seconds) noexcept {
  const double ns = seconds * static_cast<double>(kNsPerSec);
  return static_cast<TimeNs>(ns >= 0.0 ? ns + 0.5 : ns - 0.5);
}

constexpr double nsToSeconds(TimeNs ns) noexcept { return static_cast<double>(ns) * 1e-9; }
constexpr double nsToMs(TimeNs ns) noexcept { return static_cast<double>(ns) * 1e-6; }
constexpr double nsToUs(TimeNs ns) noexcept { return static_cast<double>(ns) * 1e-3; }

/// Period in ns of a rate in Hz. The caller validates rate_hz > 0.
constexpr TimeNs periodFromRateHz(double rate_hz) noexcept { return secondsToNs(1.0 / rate_hz); }

}  // namespace aerobat::core
