#pragma once
/// \file summarize_command.hpp
/// `aerobat summarize DIR`: rebuild DIR/summary.json from what the flight recorder left
/// (run.json, trajectory.csv, plans.csv, events.jsonl) — for a run that died before writing
/// its own. The outcome is the one its events name (goal_reached, collision, timeout,
/// aborted), else `incomplete`. Rebuilt from the rows: flight time and goal distance (last
/// trajectory row), min clearance (the true positions against run.json's world), position
/// RMSE and final error (over the trajectory rows that have an estimate: the truth and the
/// estimate at each sim step, not at each estimate as a live run measures them), divergences
/// (estimator_reset events), the planner figures (plans.csv). Not rebuilt (0 or left out):
/// frames_dropped, the mapping block, the task statistics (`tasks` is empty), dds, setup.

#include <filesystem>

#include "aerobat/apps/run_outputs.hpp"

namespace aerobat::apps {

/// The summary of the run recorded in `dir`. Throws core::ConfigError naming the file that is
/// missing or malformed.
[[nodiscard]] RunSummary summarizeRecording(const std::filesystem::path& dir);

/// The whole command: writes DIR/summary.json; returns the exit code (0).
int summarizeCommand(const std::filesystem::path& dir);

}  // namespace aerobat::apps
