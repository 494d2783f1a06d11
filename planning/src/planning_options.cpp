#include "aerobat/planning/planning_options.hpp"

#include <sstream>

namespace aerobat::planning {

const char* horizonMethodName(HorizonMethod m) noexcept {
  switch (m) {
    case HorizonMethod::kTime: return "time";
    case HorizonMethod::kFrontierMidpoint: return "frontier_midpoint";
    case HorizonMethod::kFrontierPrediction: return "frontier_prediction";
  }
  return "unknown";
}

PlanningOptions PlanningOptions::fromConfig(const core::ConfigNode& planner) {
  PlanningOptions o;
  const PlanningOptions d;  // defaults

  o.rrt.goal_bias = planner.getNumber("rrt_goal_bias", d.rrt.goal_bias, 0.0, 1.0);
  o.rrt.radius_m = planner.getNumber("rrt_radius_m", d.rrt.radius_m, 0.0, 10.0);
  o.rrt.time_cap_ms = planner.getNumber("rrt_time_cap_ms", d.rrt.time_cap_ms, 0.0, 10'000.0);
  o.rrt.max_iterations = static_cast<int>(planner.getInt("rrt_max_iterations", d.rrt.max_iterations, 1, 10'000'000));
  o.rrt.z_min_m = planner.getNumber("z_min_m", d.rrt.z_min_m, -1e4, 1e4);
  o.rrt.z_max_m = planner.getNumber("z_max_m", d.rrt.z_max_m, -1e4, 1e4);
  if (!(o.rrt.z_max_m > o.rrt.z_min_m)) {
    std::ostringstream os;
    os << "value " << o.rrt.z_max_m << " must be above z_min_m (" << o.rrt.z_min_m << ")";
    planner.fail("z_max_m", os.str());
  }

  o.smoothing.kappa_max = planner.getNumber("kappa_max", d.smoothing.kappa_max, 1e-3, 1e3);

  o.speed.v_max_mps = planner.getNumber("v_max_mps", d.speed.v_max_mps, 0.1, 100.0);
  o.speed.v_min_mps = planner.getNumber("v_min_mps", d.speed.v_min_mps, 0.01, 100.0);
  if (o.speed.v_min_mps > o.speed.v_max_mps) {
    std::ostringstream os;
    os << "value " << o.speed.v_min_mps << " must not exceed v_max_mps (" << o.speed.v_max_mps << ")";
    planner.fail("v_min_mps", os.str());
  }
  o.speed.curvature_gain = planner.getNumber("speed_curvature_gain", d.speed.curvature_gain, 0.0, 1e3);

  const std::string method =
      planner.getEnum("horizon", horizonMethodName(d.horizon.method), {"time", "frontier_midpoint", "frontier_prediction"});
  o.horizon.method = method == "time"                ? HorizonMethod::kTime
                     : method == "frontier_midpoint" ? HorizonMethod::kFrontierMidpoint
                                                     : HorizonMethod::kFrontierPrediction;
  o.horizon.time_horizon_s = planner.getNumber("time_horizon_s", d.horizon.time_horizon_s, 0.01, 60.0);
  return o;
}

std::string PlanningOptions::describe() const {
  std::ostringstream os;
  os << "planner geometry:\n  rrt: goal_bias " << rrt.goal_bias << ", radius " << rrt.radius_m << " m, time cap ";
  if (rrt.time_cap_ms > 0.0) {
    os << rrt.time_cap_ms << " ms";
  } else {
    os << "none";
  }
  os << ", max " << rrt.max_iterations << " iterations, z band [" << rrt.z_min_m << ", " << rrt.z_max_m
     << "] m, range ";
  if (rrt.range_m > 0.0) {
    os << rrt.range_m << " m";
  } else {
    os << "auto";
  }
  os << ", edge step " << rrt.motion_resolution_cells << " cells, simplify " << (rrt.simplify ? "on" : "off") << "\n"
     << "  smoothing: G2CBS, kappa_max " << smoothing.kappa_max << " 1/m\n"
     << "  speed: v = max(" << speed.v_min_mps << ", " << speed.v_max_mps << " - " << speed.curvature_gain
     << " * kappa) m/s, sampled every " << speed.sample_ds_m << " m\n"
     << "  horizon: " << horizonMethodName(horizon.method) << ", T_H " << horizon.time_horizon_s << " s\n";
  return os.str();
}

}  // namespace aerobat::planning
