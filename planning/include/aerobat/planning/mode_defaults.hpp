#pragma once
/// \file mode_defaults.hpp
/// The planner defaults that depend on the mission's modes (map, sensor, horizon method): the
/// one place they are set, applied at load before the mission's own keys win, and printed with
/// the options (STYLE.md rule 4). Every other planner default is a struct default in its
/// options header. Why each value is what it is: docs/mapping.md (what the frontier methods
/// add to the thesis' Algorithm 3).

#include "aerobat/core/config.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/planning/nmpc_planner.hpp"

namespace aerobat::planning {

/// Apply the mode-dependent defaults to `o` for every key the mission's `planner` block does
/// not set itself:
/// - map observed: RRT regrown every cycle (no path reuse), best of 8 trees with unknown
///   stretches weighted 2×, a 32-iteration transcription budget (cold starts in a growing map
///   take more than a known map's), and cold starts from the RRT guide for stereo (its map
///   reaches only a few metres ahead, so the horizon jumps as walls come into view) while
///   LIDAR keeps warm starts;
/// - map known: no known-space field (a known map has no unknown cells).
void applyModeDefaults(NmpcOptions& o, const core::ConfigNode& planner, core::MapMode map, core::SensorKind sensor);

/// planner.prediction_s when the mission does not set it: 0.1 s for frontier_prediction (it
/// plans on a predicted map, thesis §6.4.3), else 0 (no prediction).
[[nodiscard]] double defaultPredictionS(HorizonMethod method) noexcept;

}  // namespace aerobat::planning
