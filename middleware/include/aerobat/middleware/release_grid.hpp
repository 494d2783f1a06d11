#pragma once
/// \file release_grid.hpp
/// Release times of a periodic task and the overrun (skip) policy, shared by both executors.
///
/// Releases lie on a fixed grid t_k = t0 + k * period (t0 = 0 in run time), so periods never
/// drift however long the steps take (no relative sleeps). Overrun policy: if the step of
/// release k ends after t_{k+1}, the releases it ran over are skipped and the task is next
/// released at the first grid point at or after the end of the step; each skipped release
/// counts one overrun. A step ending exactly on a grid point is released there without
/// delay (no skip). Example: a step taking 2.5 periods skips 2 releases.

#include <cstdint>

#include "aerobat/core/time.hpp"

namespace aerobat::middleware {

/// Where the next release goes after a step ended.
struct NextRelease {
  std::int64_t index = 0;     ///< grid index of the next release
  std::uint64_t skipped = 0;  ///< releases skipped (overruns), 0 normally
};

/// Fixed release grid of one task. Pure arithmetic; any thread.
class ReleaseGrid {
 public:
  /// `period_ns` > 0 (validated by TaskConfig).
  explicit constexpr ReleaseGrid(core::TimeNs period_ns, core::TimeNs t0_ns = 0) noexcept
      : period_ns_(period_ns), t0_ns_(t0_ns) {}

  [[nodiscard]] constexpr core::TimeNs releaseNs(std::int64_t index) const noexcept {
    return t0_ns_ + index * period_ns_;
  }

  /// The next release after the step of release `index` ended at `t_end_ns`.
  [[nodiscard]] constexpr NextRelease next(std::int64_t index, core::TimeNs t_end_ns) const noexcept {
    const std::int64_t following = index + 1;
    if (t_end_ns <= releaseNs(following)) return {following, 0};
    // First j with t0 + j * period >= t_end (ceiling division; t_end > t0 here).
    const core::TimeNs since_t0 = t_end_ns - t0_ns_;
    const std::int64_t j = (since_t0 + period_ns_ - 1) / period_ns_;
    return {j, static_cast<std::uint64_t>(j - following)};
  }

  [[nodiscard]] constexpr core::TimeNs periodNs() const noexcept { return period_ns_; }

 private:
  core::TimeNs period_ns_;
  core::TimeNs t0_ns_;
};

static_assert(ReleaseGrid(10).next(0, 10).skipped == 0);
static_assert(ReleaseGrid(10).next(0, 25).index == 3 && ReleaseGrid(10).next(0, 25).skipped == 2);
static_assert(ReleaseGrid(10).next(0, 20).index == 2 && ReleaseGrid(10).next(0, 20).skipped == 1);

}  // namespace aerobat::middleware
