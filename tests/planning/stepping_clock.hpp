#pragma once
/// \file stepping_clock.hpp
/// A fake core::WallClock for the planners' time-budget tests: every reading advances it by a
/// fixed step, so a budget runs out after a known number of readings on any machine.

#include <cstdint>

#include "aerobat/core/wall_clock.hpp"

namespace aerobat::planning {

class SteppingClock final : public core::WallClock {
 public:
  explicit SteppingClock(core::TimeNs step_ns) noexcept : step_ns_(step_ns) {}
  [[nodiscard]] core::TimeNs nowNs() const noexcept override {
    ++readings_;
    return now_ns_ += step_ns_;
  }
  [[nodiscard]] std::uint64_t readings() const noexcept { return readings_; }

 private:
  core::TimeNs step_ns_;
  mutable core::TimeNs now_ns_ = 0;
  mutable std::uint64_t readings_ = 0;
};

}  // namespace aerobat::planning
