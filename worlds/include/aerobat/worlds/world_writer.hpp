#pragma once
/// \file world_writer.hpp
/// A generated world on disk: `NAME.pgm` + `NAME.yaml` (map_server, DESIGN.md §3; full wall
/// texture), `NAME.mission.yaml` (a complete mission for `aerobat run`, with `tags:`) and
/// `NAME.path.csv` (the route's centre line, for tests and plots); and the folder's index.

#include <filesystem>
#include <string>
#include <vector>

#include "aerobat/worlds/world_generator.hpp"

namespace aerobat::worlds {

/// What the written mission flies.
struct MissionFileOptions {
  std::string airframe = "airframes/edge540.yaml";  ///< relative to the mission file
  double speed_mps = 6.0;                           ///< start.speed
  double goal_tolerance_m = 0.5;
  /// time_limit_s = path length / time_limit_speed_mps + time_limit_extra_s, rounded up.
  double time_limit_speed_mps = 1.5;
  double time_limit_extra_s = 10.0;
  double min_turn_radius_m = 0.0;  ///< written into the path file's header
  double required_clearance_m = 0.0;
};

/// The mission's time limit for a path of `path_length_m`.
[[nodiscard]] double missionTimeLimit(double path_length_m, const MissionFileOptions& m);

/// Write the world's four files into `dir` (which must exist). Throws core::ConfigError when a
/// file cannot be written.
void writeWorldFiles(const GeneratedWorld& w, const std::filesystem::path& dir, const MissionFileOptions& m);

/// `index.yaml` and `index.md`: every world with its tags, size, path and seed.
void writeIndex(const std::vector<GeneratedWorld>& worlds, const std::filesystem::path& dir,
                const MissionFileOptions& m);

}  // namespace aerobat::worlds
