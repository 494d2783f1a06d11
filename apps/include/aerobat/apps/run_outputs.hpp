#pragma once
/// \file run_outputs.hpp
/// The files `aerobat run --out DIR` writes at the end of a run (DESIGN.md §5): summary.json,
/// timing.csv, map.bt, report.svg — and the summary figures they share.

#include <filesystem>
#include <string>
#include <vector>

#include "aerobat/apps/mission.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/apps/report_svg.hpp"
#include "aerobat/apps/telemetry_task.hpp"
#include "aerobat/middleware/task_stats.hpp"

namespace aerobat::apps {

/// Non-empty buckets of one task's execution-time histogram.
using TimingHistogram = std::vector<HistogramBin>;

struct RunSummary {
  std::string mission;
  unsigned long seed = 0;
  core::ClockKind clock = core::ClockKind::kLockstep;
  bool exec_time_measured = false;  ///< lockstep with --exec-time measured (summary.json exec_time)
  core::Outcome outcome = core::Outcome::kRunning;
  bool success = false;
  double goal_distance_m = 0.0;
  double flight_time_s = 0.0;
  double min_clearance_m = 0.0;
  core::EstimatorKind estimator = core::EstimatorKind::kTruth;
  double position_rmse_m = 0.0;       ///< over every published estimate, against the truth then
  double final_position_error_m = 0.0;
  std::uint64_t divergences = 0;      ///< estimator divergences (each followed by a re-initialisation)
  std::uint64_t frames_dropped = 0;   ///< stereo frames the estimation queue rejected (full)
  /// Along the trajectory (every published estimate against the truth then): mean position
  /// error, mean and final trace of the position covariance, and the NEES per degree of
  /// freedom of position and attitude (e^T P^-1 e / 3 from the full 3×3 blocks; 0 without a
  /// covariance). Consistent: ≈ 1; < 1 conservative.
  double position_error_mean_m = 0.0;
  double position_cov_trace_mean_m2 = 0.0;
  double position_cov_trace_final_m2 = 0.0;
  double nees_position_per_dof = 0.0;
  double nees_attitude_per_dof = 0.0;
  /// Perception: per camera frame the estimator saw, the mean Σσ of its tracked features (θ
  /// from their pixels) and the mean number tracked; 0 without frames.
  std::uint64_t perception_frames = 0;
  double visibility_mean = 0.0;
  double features_tracked_mean = 0.0;
  /// Planner: mean Σσ of the feasible plans with the visibility cost (0 when off).
  double plan_visibility_mean = 0.0;
  long long solves = 0, feasible = 0;
  double solve_p50_ms = 0.0, solve_p99_ms = 0.0, cycle_p99_ms = 0.0;
  /// Observed-map updates (map: observed): count and wall time per update, ms.
  bool observed_map = false;
  long long map_updates = 0;
  double map_update_p50_ms = 0.0, map_update_p99_ms = 0.0;
  std::vector<middleware::TaskStatsSnapshot> tasks;
  std::vector<TimingHistogram> histograms;  ///< parallel to tasks
  std::vector<std::string> setup_report;
  bool dds_active = false;
  std::uint64_t dropped_logs = 0;
  Eigen::Vector3d collision_p_W = Eigen::Vector3d::Zero();
  int stop_signal = 0;  ///< the signal that stopped the run (SIGINT, ...); 0: none
};


/// Fill the estimation and planner figures of `s` from the flight log.
void summariseLog(const FlightLog& log, RunSummary& s);

[[nodiscard]] std::string summaryJson(const RunSummary& s);

/// Make `dir` ready for the outputs of a run before anything flies: created when absent, and
/// a directory this process can create files in. Throws core::ConfigError naming `--out DIR`.
void prepareOutputDir(const std::filesystem::path& dir);

/// Write the end-of-run files into `dir` (created): summary.json, timing.csv, map.bt and
/// report.svg, each whole or not at all (AtomicFile): a file that cannot be written is left
/// out and the others are still written. Throws std::runtime_error naming every file that
/// could not be written. The streamed files (trajectory.csv, plans.csv, events.jsonl) are the
/// flight recorder's (flight_recorder.hpp).
void writeRunOutputs(const std::filesystem::path& dir, const Mission& mission, const FlightLog& log,
                     const RunSummary& summary);

/// Print the end-of-run summary table.
void printSummaryTable(const RunSummary& s);

}  // namespace aerobat::apps
