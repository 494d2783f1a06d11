#include "aerobat/planning/horizon_frontier_options.hpp"

#include <sstream>

namespace aerobat::planning {

void FrontierHorizonOptions::readConfig(const core::ConfigNode& planner) {
  max_horizon_s = planner.getNumber("frontier_max_horizon_s", max_horizon_s, 0.0, 10.0);
  approach_time_s = planner.getNumber("frontier_approach_time_s", approach_time_s, 0.0, 10.0);
  intersection_clearance_m = planner.getNumber("frontier_intersection_clearance_m", intersection_clearance_m, 0.0, 10.0);
}

std::string FrontierHorizonOptions::describe() const {
  std::ostringstream os;
  os << "frontier horizon: max " << max_horizon_s << " s along the path, approach time " << approach_time_s
     << " s, intersection clearance " << intersection_clearance_m << " m, min crossing arc " << min_crossing_arc_m
     << " m, min midpoint ahead " << min_midpoint_ahead_m << " m\n";
  return os.str();
}

}  // namespace aerobat::planning
