#pragma once
/// \file campaign_command.hpp
/// `aerobat campaign`: many lockstep runs of one mission over a grid of settings, one child
/// process per run (a crash stays a crash of one run), aggregated into the thesis' table
/// layout (Tables 6.1 and 6.2: successes / runs per setting).
///
/// Layout of `--out DIR`:
///   DIR/table.md, DIR/table.json            the aggregated table (DESIGN.md §5)
///   DIR/<cell>/seed_<S>/summary.json, ...   every output of each run (`aerobat run --out`)
///   DIR/<cell>/seed_<S>/run.log             the run's stdout and stderr
/// `<cell>` names the varied settings (`sensor-lidar__planner.horizon-time`), or `runs` when
/// nothing is varied. Run i of every cell uses seed `--seed` + i, so cells are paired: the
/// same initial perturbations meet every setting.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "aerobat/apps/cli.hpp"
#include "aerobat/core/stats.hpp"

namespace aerobat::apps {

/// One combination of the varied settings (key, value), in `--vary` order.
using CampaignCell = std::vector<std::pair<std::string, std::string>>;

/// Every combination of the `--vary` lists, the first key varying slowest; one empty cell when
/// nothing is varied.
[[nodiscard]] std::vector<CampaignCell> campaignCells(const CampaignArgs& args);

/// Folder name of a cell inside the campaign's output folder. Characters other than letters,
/// digits, `.`, `-` and `_` become `_`, so two settings may map to one name: campaignCommand
/// refuses such a campaign before any run (core::ConfigError naming both settings).
[[nodiscard]] std::string cellFolderName(const CampaignCell& cell);
/// `name` with every character but letters, digits, `.`, `-` and `_` turned into `_`.
[[nodiscard]] std::string folderSafe(std::string name);

/// `key=value ...` of a cell, `all` when nothing is varied (progress lines, tables, errors).
[[nodiscard]] std::string campaignCellLabel(const CampaignCell& cell);

/// What one run left in its summary.json (or why it has none).
struct CampaignRunResult {
  unsigned long seed = 0;
  bool completed = false;  ///< the child exited 0 and wrote a readable summary.json
  std::string failure;     ///< when not completed: exit status or unreadable summary
  /// Stopped by a signal before it ended on its own (its summary says `aborted`, or it ended
  /// by a signal or with exit code 128 + n while the campaign was being interrupted): listed
  /// apart, neither a success nor a failure, and left out of the success ratio.
  bool aborted = false;
  std::string outcome;     ///< reached | collided | timeout | aborted
  bool success = false;
  double goal_distance_m = 0.0;
  double flight_time_s = 0.0;
  double min_clearance_m = 0.0;
  double position_rmse_m = 0.0;
  double final_position_error_m = 0.0;
  double visibility_mean = 0.0;        ///< summary.json perception (0 when absent)
  double features_tracked_mean = 0.0;
  long long solves = 0, feasible = 0;
  double solve_p50_ms = 0.0;
  long long planning_misses = 0, control_misses = 0;
  double wall_s = 0.0;  ///< wall-clock duration of the child process
  /// A failed run's class (failure_triage.hpp: collision_room, no_feasible_plan, ...; `crashed`
  /// when it left no readable outputs) and its evidence; empty for successes and aborted runs.
  std::string failure_class;
  std::string failure_detail;
};

/// Read a run's summary.json. Throws std::runtime_error naming the file when it is missing or
/// lacks a field of the DESIGN.md §5 schema.
[[nodiscard]] CampaignRunResult readRunSummary(const std::filesystem::path& summary_json);

struct CampaignCellResult {
  CampaignCell cell;
  std::vector<CampaignRunResult> runs;  ///< in seed order
  [[nodiscard]] long successes() const;
  [[nodiscard]] long completed() const;
  [[nodiscard]] long aborted() const;
};

/// table.md (thesis layout: rows = values of the first varied key, columns = the last one's;
/// one row per combination of the middle keys) followed by a per-cell detail table. Aborted
/// runs are counted and listed per setting, outside the successes / runs ratio.
[[nodiscard]] std::string campaignTableMarkdown(const CampaignArgs& args, const std::vector<CampaignCellResult>& cells);
[[nodiscard]] std::string campaignTableJson(const CampaignArgs& args, const std::vector<CampaignCellResult>& cells);

/// The whole command. `exe` is the `aerobat` executable the runs are started from. Validates
/// the settings' folder names and the mission once per cell, and prepares `--out`
/// (core::ConfigError before any run starts; an error in a `--vary` value says `--vary`).
/// The runs execute on the backend `--backend` names (campaign_backend.hpp); `--resume DIR`
/// collects the Slurm campaign recorded in DIR instead (validated when it was submitted).
/// Returns 0 when every run completed whatever its outcome, 1 when a run crashed or was
/// aborted, or the campaign was interrupted.
int campaignCommand(const CampaignArgs& args, const std::filesystem::path& exe);

/// Name a failed run's class from its outputs in `run_dir` (failure_triage.hpp) into
/// r.failure_class / failure_detail; `crashed` for a run without outputs, `unknown` (with the
/// reason) when its outputs cannot be read.
void triageInto(CampaignRunResult& r, const std::filesystem::path& run_dir);

/// Load args.mission once per setting of `cells` (and refuse settings whose folders collide):
/// core::ConfigError before anything flies; an error in a `--vary` value says `--vary`.
void validateCampaignSettings(const CampaignArgs& args, const std::vector<CampaignCell>& cells);

/// campaignCommand of one mission (args.mission); also hands back every cell's results when
/// `results` is not null (after the tables are written).
int campaignOfOneMission(const CampaignArgs& args, const std::filesystem::path& exe,
                         std::vector<CampaignCellResult>* results);

/// Several missions (args.missions, more than one): every mission is validated first (with
/// every setting), then flown as its own campaign into `--out`/<mission folder>/ (same runs,
/// seeds and settings for each), and `--out`/table.md and table.json gather them: one row per
/// mission with its `tags:` and, per setting, successes / completed runs with a 95 % Wilson
/// interval, the failed seeds, and a total row. An interrupted campaign stops after the mission
/// it was flying. `--resume` takes one mission's folder.
int campaignOfMissions(const CampaignArgs& args, const std::filesystem::path& exe);

/// One mission's line of a campaign of several.
struct CampaignMissionResult {
  std::string name;                   ///< the mission's folder name (from its file name)
  std::string file;                   ///< as given
  std::vector<std::string> tags;      ///< the mission's `tags:` (empty when it has none)
  std::vector<CampaignCellResult> cells;
};
/// The 95 % Wilson score interval of a success rate (core/stats.hpp).
using core::wilsonInterval;
[[nodiscard]] std::string missionsTableMarkdown(const CampaignArgs& args, const std::vector<CampaignMissionResult>& missions);
[[nodiscard]] std::string missionsTableJson(const CampaignArgs& args, const std::vector<CampaignMissionResult>& missions);

}  // namespace aerobat::apps
