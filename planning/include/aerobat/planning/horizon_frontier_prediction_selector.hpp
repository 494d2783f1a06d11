#pragma once
/// \file horizon_frontier_prediction_selector.hpp
/// Thesis §6.4.3, frontier and map prediction: the RRT is planned on the predicted map
/// (mapping::MapPredictor; the caller passes it as context.map) and the horizon point is where
/// that path crosses a frontier of the *current* map (context.current_grid): the crossing point
/// itself, on the path, with the path's velocity there. Trajectories stay within the known
/// map, aimed at the point of the frontier the prediction says leads on. No crossing: the
/// time-horizon point.

#include "aerobat/planning/horizon_frontier_options.hpp"
#include "aerobat/planning/horizon_selector.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"

namespace aerobat::planning {

/// Not thread-safe (frontier search scratch); the planning task owns it.
class FrontierPredictionSelector final : public HorizonSelector {
 public:
  explicit FrontierPredictionSelector(const FrontierHorizonOptions& options = {});
  /// `path` was planned on context.map (the predicted map); frontiers are those of
  /// context.current_grid (context.frontiers when given, else searched from
  /// context.p_vehicle_W). Without a current grid, context.map's grid stands in.
  HorizonPoint select(const TimedPath& path, const HorizonContext& context) override;
  [[nodiscard]] HorizonMethod method() const noexcept override { return HorizonMethod::kFrontierPrediction; }

 private:
  FrontierHorizonOptions options_;
  TimeHorizonSelector time_;
  mapping::FrontierSearch search_;
  mapping::FrontierSet own_;
};

}  // namespace aerobat::planning
