#pragma once
/// \file problem_log.hpp
/// Recorded planning problems (`aerobat run … --record-problems FILE`): every transcription
/// problem of a flight as the planner posed it, so benchmarks and tests replay real problems.
///
/// File: JSON Lines. The first line names the format and the flight,
///   {"format": "aerobat-problems", "version": 1, "mission": PATH, "set": ["k=v", …], "seed": N}
/// then, in flight order, grid lines (each occupancy grid a field was built from, once)
///   {"grid": ID, "width": W, "height": H, "resolution": R, "origin": [x, y], "cells": RLE}
/// (RLE: runs "<count><f|o|u>" of free, occupied, unknown cells, row-major from the origin)
/// and problem lines
///   {"problem": SEQ, "t_plan_ns", "t_start_ns", "x_initial": [16], "x_final": [16],
///    "u_guess": [4], "guide_duration_s", "guide_p_W": [[x, y, z]…], "at_goal",
///    "features_W": [[x, y, z]…], "field": {"grid": ID, "unknown": "free"|"occupied",
///    "footprint": {"p": [x, y], "m": M}, "dilation_m": D (only when > 0)}, "warm_start": {"t_start_ns", "h_s", "x": [[16]…],
///    "u": [[4]…], "xdot": [[16]…]} (absent: cold), "result": {"feasible", "iterations", "visibility"}}.
/// Doubles are written so they read back bit-exact. The field of a problem is
/// DistanceField2D(grid, unknown), or with `footprint` planning::knownSpaceField(grid, p, m, D),
/// exactly as the planner built it. Replay with the mission's transcription options and
/// airframe (loadMission(mission, set)).
///
/// Threads: the planning task builds RecordedProblems; the ProblemLogSink writes them on the
/// flight recorder's thread; readProblemLog() anywhere.

#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "aerobat/apps/append_file.hpp"
#include "aerobat/apps/flight_recorder.hpp"
#include "aerobat/core/trajectory.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"
#include "aerobat/planning/direct_transcription.hpp"

namespace aerobat::apps {

/// One planning problem and how the planner's solve of it ended.
struct RecordedProblem {
  std::uint64_t seq = 0;
  core::TimeNs t_plan_ns = 0;
  planning::TranscriptionProblem problem;  ///< field null
  /// The field's source: DistanceField2D(*grid, unknown), or knownSpaceField(*grid,
  /// footprint_p_W, footprint_m, dilation_m) when known_space.
  std::shared_ptr<const mapping::OccupancyGrid2D> grid;
  mapping::UnknownPolicy unknown = mapping::UnknownPolicy::kFree;
  bool known_space = false;
  Eigen::Vector2d footprint_p_W = Eigen::Vector2d::Zero();
  double footprint_m = 0.0;
  double dilation_m = 0.0;  ///< planner.known_space_dilation_m (logged only when > 0)
  core::Trajectory warm_start;  ///< empty: a cold start
  bool feasible = false;
  int iterations = 0;
  double visibility = 0.0;

  /// The distance field the planner solved this problem on.
  [[nodiscard]] mapping::DistanceField2D field() const;
};

/// Writes the problems of the plan records that carry one.
class ProblemLogSink final : public RecordSink {
 public:
  /// Create `path` and write the header line. Throws std::runtime_error naming the file.
  ProblemLogSink(const std::filesystem::path& path, const std::string& mission, const std::vector<std::string>& sets,
                 unsigned long seed);
  void write(const RecordBatch& batch) noexcept override;
  void finish() override;

 private:
  AppendFile file_;
  std::unordered_map<const mapping::OccupancyGrid2D*, int> grid_ids_;
  std::vector<std::shared_ptr<const mapping::OccupancyGrid2D>> grids_;  ///< kept so pointers stay unique
};

struct ProblemLog {
  std::string mission;
  std::vector<std::string> sets;
  unsigned long seed = 0;
  std::vector<RecordedProblem> problems;
};

/// Read a file ProblemLogSink wrote. Throws core::ConfigError naming the file and line.
[[nodiscard]] ProblemLog readProblemLog(const std::filesystem::path& path);

}  // namespace aerobat::apps
