#include "aerobat/planning/mode_defaults.hpp"

namespace aerobat::planning {

void applyModeDefaults(NmpcOptions& o, const core::ConfigNode& planner, core::MapMode map, core::SensorKind sensor) {
  if (map == core::MapMode::kObserved) {
    if (!planner.has("rrt_attempts")) o.rrt_attempts = 8;
    if (!planner.has("rrt_unknown_weight")) o.rrt_unknown_weight = 2.0;
    if (!planner.has("reuse_rrt_path")) o.reuse_rrt_path = false;
    if (!planner.has("max_iterations")) o.transcription.max_iterations = 32;
    if (!planner.has("warm_start")) o.transcription.warm_start = sensor != core::SensorKind::kStereo;
  } else {
    o.known_space = false;
  }
}

double defaultPredictionS(HorizonMethod method) noexcept {
  return method == HorizonMethod::kFrontierPrediction ? 0.1 : 0.0;
}

}  // namespace aerobat::planning
