#pragma once
/// \file campaign_slurm.hpp
/// `aerobat campaign --backend slurm`: the campaign's runs as Slurm job arrays, one run per
/// array task, on a filesystem the nodes share.
///
/// The campaign writes into `--out DIR/slurm/`:
///   runs.txt          one line per run: its folder, then the `aerobat run` command, every word
///                     shell-quoted (absolute paths: mission, `--set world/airframe`, folders,
///                     the binary); array task i of a submission flies line offset + i + 1
///   rerun_<N>.txt     the same for the runs `--resume DIR --rerun-missing` submitted again
///   run_task.sh       the batch script: runs one line, run.log in the run's folder, and writes
///                     a start and an end record (exit code, wall time) to the task's log
///   logs/<A>_<i>.out  Slurm's --output of task i of array job A (slurmstepd's notes too)
///   campaign.json     what was submitted (the campaign's arguments, the binary, the arrays and
///                     which run each task flies): what `--resume DIR` reads
/// Grids larger than the cluster's MaxArraySize are split into several arrays.
///
/// How a run ended comes from Slurm's job state (squeue, then sacct where accounting exists)
/// and its task's log: a run killed by the cluster (time limit, memory, node failure,
/// preemption) is a failed run with that reason; a run cancelled (scancel) is aborted, listed
/// apart; a run whose task never started because the campaign itself was interrupted is left
/// out, as locally.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aerobat/apps/campaign_backend.hpp"

namespace aerobat::apps {

/// The Slurm backend for `args` (fresh, or `--resume` when args.resume_dir is set). Reads the
/// cluster's settings (`scontrol show config`): throws std::runtime_error when there is no
/// reachable Slurm.
[[nodiscard]] std::unique_ptr<CampaignBackend> makeSlurmBackend(const CampaignArgs& args,
                                                                const std::vector<CampaignCell>& cells,
                                                                const std::filesystem::path& exe);

/// The arguments a Slurm campaign in `given.resume_dir` was submitted with (from its
/// slurm/campaign.json), with `--out` absolute and what `given` may change (--rerun-missing,
/// --jobs, --slurm-*). Throws core::ConfigError when DIR holds no Slurm campaign.
[[nodiscard]] CampaignArgs recordedSlurmCampaign(const CampaignArgs& given);

/// What the campaign knows of one array task.
struct SlurmTaskEvidence {
  std::string state;             ///< Slurm's job state; empty: neither squeue nor sacct knows the task
  bool started = false;          ///< its log exists: the task began on a node
  std::optional<int> exit_code;  ///< `aerobat run`'s exit status, from the task's end record
  double wall_s = 0.0;           ///< the run's wall time, from the end record
  std::string stepd_note;        ///< slurmstepd's `*** JOB ... CANCELLED AT ... ***` or oom-kill line
};

/// Fill `started`, `exit_code`, `wall_s` and `stepd_note` from a task's Slurm log.
void readSlurmTaskLog(const std::filesystem::path& log, SlurmTaskEvidence& e);

enum class SlurmTaskVerdict { kPending, kRunning, kEnded, kNeverRan };

struct SlurmTaskJudgement {
  SlurmTaskVerdict verdict = SlurmTaskVerdict::kPending;
  CampaignRunResult result;  ///< when kEnded (seed not set)
};

/// How the run in `dir` stands, given what is known of its task. `interrupted`: this campaign
/// was interrupted and cancelled its arrays (a task cancelled before it started is then
/// kNeverRan, left out of the tables; otherwise it is an aborted run).
[[nodiscard]] SlurmTaskJudgement judgeSlurmTask(const SlurmTaskEvidence& e, const std::filesystem::path& dir,
                                                bool interrupted);

/// The text of run_task.sh.
[[nodiscard]] std::string slurmTaskScript();

/// One line of a run list: `dir` and then the command, each word shell-quoted.
[[nodiscard]] std::string slurmRunListLine(const std::filesystem::path& dir, const std::vector<std::string>& command);

/// `args` with every path a node must resolve made absolute against `cwd`: the mission and
/// the values of the path keys (`world`, `airframe`) in `--set`; `cell` likewise.
[[nodiscard]] CampaignArgs absoluteCampaignPaths(const CampaignArgs& args, const std::filesystem::path& cwd);
[[nodiscard]] CampaignCell absoluteCellPaths(const CampaignCell& cell, const std::filesystem::path& cwd);

}  // namespace aerobat::apps
