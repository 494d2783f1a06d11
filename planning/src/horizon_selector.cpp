#include "aerobat/planning/horizon_selector.hpp"

#include <string>

#include "aerobat/core/config.hpp"
#include "aerobat/planning/horizon_frontier_midpoint_selector.hpp"
#include "aerobat/planning/horizon_frontier_prediction_selector.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"

namespace aerobat::planning {

const char* horizonRuleName(HorizonRule r) noexcept {
  switch (r) {
    case HorizonRule::kTimeHorizon: return "time_horizon";
    case HorizonRule::kGoal: return "goal";
    case HorizonRule::kPathEnd: return "path_end";
    case HorizonRule::kFrontierMidpoint: return "frontier_midpoint";
    case HorizonRule::kFrontierIntersection: return "frontier_intersection";
    case HorizonRule::kSensingGap: return "sensing_gap";
  }
  return "unknown";
}

std::unique_ptr<HorizonSelector> makeHorizonSelector(const HorizonOptions& options) {
  switch (options.method) {
    case HorizonMethod::kTime: return std::make_unique<TimeHorizonSelector>();
    case HorizonMethod::kFrontierMidpoint:
    case HorizonMethod::kFrontierPrediction: break;
  }
  throw core::ConfigError(std::string("planner.horizon: '") + horizonMethodName(options.method) +
                          "' needs the frontier options (makeHorizonSelector(options, frontier_options))");
}

std::unique_ptr<HorizonSelector> makeHorizonSelector(const HorizonOptions& options,
                                                     const FrontierHorizonOptions& frontier) {
  switch (options.method) {
    case HorizonMethod::kTime: return std::make_unique<TimeHorizonSelector>();
    case HorizonMethod::kFrontierMidpoint: return std::make_unique<FrontierMidpointSelector>(frontier);
    case HorizonMethod::kFrontierPrediction: return std::make_unique<FrontierPredictionSelector>(frontier);
  }
  throw core::ConfigError(std::string("planner.horizon: unknown method ") +
                          std::to_string(static_cast<int>(options.method)));
}

HorizonPoint TimeHorizonSelector::select(const TimedPath& path, const HorizonContext& context) {
  HorizonPoint hp;
  const double t_h = context.time_horizon_s;
  if (path.duration() > t_h) {
    hp.t_s = t_h;
    hp.rule = HorizonRule::kTimeHorizon;
  } else {
    hp.t_s = path.duration();
    const bool at_goal = (path.positionAt(hp.t_s) - context.goal_W).norm() <= context.goal_tolerance_m;
    hp.rule = at_goal ? HorizonRule::kGoal : HorizonRule::kPathEnd;
  }
  hp.p_W = path.positionAt(hp.t_s);
  hp.v_W = path.velocityAt(hp.t_s);
  hp.s_m = path.sAt(hp.t_s);
  return hp;
}

}  // namespace aerobat::planning
