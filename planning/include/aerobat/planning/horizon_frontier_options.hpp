#pragma once
/// \file horizon_frontier_options.hpp
/// Options of the frontier horizon selectors (thesis §6.4.1, §6.4.3). Kept apart from
/// horizon_selector.hpp so that the factory there can take them without a cycle.

#include <string>

#include "aerobat/core/config.hpp"
#include "aerobat/mapping/frontier_search.hpp"

namespace aerobat::planning {

struct FrontierHorizonOptions {
  /// Frontier search the selectors run themselves when the context carries no frontiers
  /// (min_cells: mapping.frontier_min_cells).
  mapping::FrontierSearchOptions search;
  /// Crossings within this arc length of the path's start are ignored: they are the
  /// vehicle's own cells, on the frontier whenever the sensor has only just seen them
  /// (start-up), and a horizon point there would leave the transcription nowhere to go.
  double min_crossing_arc_m = 0.3;
  /// A path that steps from known space straight into unknown space (between two samples it
  /// skipped the band of frontier cells, or a dropped group) crosses the frontier group that
  /// has a cell within this distance of the entry; with none, it is a sensing gap and the
  /// walk goes on (thesis §6.3: small groups are gaps, not frontiers).
  double unknown_group_radius_m = 0.3;
  /// Frontier midpoint only: a crossed group whose mean lies less than this far ahead of the
  /// vehicle (projected on the direction from the vehicle to the crossing) is passed over. The
  /// sensor's field of view leaves frontier groups beside and behind the vehicle (the edges of
  /// the first scans' fan); their mean as a horizon point would turn the vehicle around.
  double min_midpoint_ahead_m = 1.0;
  /// A crossing further along the path than this (s) is too far for one transcription: the
  /// horizon is then the point this far along the path towards it (rule time_horizon), which
  /// lies in the known space the path runs through. 0 = no cap (thesis Algorithm 3).
  double max_horizon_s = 1.5;
  /// Speed at a frontier horizon point at most (distance from the vehicle to it) / this, s
  /// (not below the path's v_min): a short view ahead — a stereo map sees ~3 m down a corridor —
  /// means arriving slowly enough to turn within what is seen next; LIDAR's 60° fan sees the
  /// side of a corner only once in it (docs/mapping.md, frontier_approach_time_s). 0 = off.
  double approach_time_s = 1.2;
  /// Frontier prediction only: an intersection with less clearance than this (m) in the map
  /// the path was planned on (the predicted map) slides along its frontier group to the
  /// nearest cell that has it. The RRT is random: its crossing lands anywhere across the
  /// frontier, and one next to a wall steers the vehicle at it (docs/mapping.md,
  /// frontier_intersection_clearance_m). 0 = off (thesis §6.4.3: the intersection itself).
  double intersection_clearance_m = 1.0;

  /// Read planner.frontier_max_horizon_s, frontier_approach_time_s and
  /// frontier_intersection_clearance_m (each 0 to 10; absent = the defaults above). `search`
  /// is left as it is: it comes from the mission's mapping block.
  void readConfig(const core::ConfigNode& planner);
  /// One line for the start-up print.
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::planning
