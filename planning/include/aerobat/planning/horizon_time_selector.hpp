#pragma once
/// \file horizon_time_selector.hpp
/// Thesis §4.3: the end state of the transcription is the position and velocity at T_H along
/// the time-parametrised smoothed path — or the goal, when the path reaches it sooner.

#include "aerobat/planning/horizon_selector.hpp"

namespace aerobat::planning {

class TimeHorizonSelector final : public HorizonSelector {
 public:
  HorizonPoint select(const TimedPath& path, const HorizonContext& context) override;
  [[nodiscard]] HorizonMethod method() const noexcept override { return HorizonMethod::kTime; }
};

}  // namespace aerobat::planning
