#pragma once
/// \file slurm_client.hpp
/// The Slurm commands `aerobat campaign --backend slurm` uses (`scontrol show config`,
/// `sbatch`, `squeue`, `sacct`, `scancel`), run as child processes found on PATH, and the
/// parsers of their output (public for tests). Nothing here knows about campaigns.
///
/// Threads: one object per thread.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace aerobat::apps {

/// What a finished command printed.
struct ToolResult {
  int exit_code = -1;  ///< -1: it could not be started or was killed by a signal
  std::string out;     ///< stdout
  std::string err;     ///< stderr (or why it could not be started)
};

/// Run argv[0] (looked up on PATH) with `argv`, stdin closed, and wait for it.
[[nodiscard]] ToolResult runTool(const std::vector<std::string>& argv);

/// The cluster settings a campaign depends on.
struct SlurmConfig {
  long max_array_size = 1001;  ///< MaxArraySize: array indices 0 .. MaxArraySize - 1
  bool accounting = false;     ///< AccountingStorageType is not accounting_storage/none: sacct works
  long kill_wait_s = 30;       ///< KillWait: SIGTERM to SIGKILL when a job is cancelled or times out
};

/// Parse `scontrol show config` (lines `Name = value`).
[[nodiscard]] SlurmConfig parseSlurmConfig(const std::string& text);

/// State of one array task by `ARRAYJOBID_TASKID`, e.g. {"123_4", "RUNNING"}.
using SlurmTaskStates = std::map<std::string, std::string>;

/// Parse `squeue -h -r --states=all -o %F|%K|%T` rows (array job id, task id, state); rows of
/// jobs that are not array tasks (task id N/A) are skipped.
[[nodiscard]] SlurmTaskStates parseSqueue(const std::string& text);

/// Parse `sacct -n -P -X -o JobID,State` rows (`123_4|CANCELLED by 0`): the state's first word.
/// Rows of pending task ranges (`123_[5-9]`) and of plain jobs are skipped.
[[nodiscard]] SlurmTaskStates parseSacct(const std::string& text);

/// True for the states a job never leaves (COMPLETED, FAILED, CANCELLED, TIMEOUT, ...).
[[nodiscard]] bool isFinalSlurmState(const std::string& state);
/// True for the states of a job waiting to start (PENDING, REQUEUED, held, ...).
[[nodiscard]] bool isPendingSlurmState(const std::string& state);

/// One `sbatch --array` submission.
struct SlurmArraySubmit {
  std::string job_name;
  std::size_t tasks = 0;          ///< indices 0 .. tasks - 1
  long max_running = 0;           ///< `%N` throttle; 0: none
  std::string output_pattern;     ///< --output (%A array job id, %a task id)
  std::string chdir;              ///< --chdir
  std::string partition;          ///< empty: the cluster's default
  std::string time_limit;         ///< empty: the partition's default
  std::vector<std::string> extra; ///< passed as they are, after the options above
  std::vector<std::string> script_and_args;
};

class SlurmClient {
 public:
  /// `scontrol show config`. Throws std::runtime_error saying what failed (no Slurm on PATH,
  /// no controller).
  [[nodiscard]] SlurmConfig config() const;
  /// `sbatch --parsable ...`: the array job's id. Throws std::runtime_error with sbatch's words.
  [[nodiscard]] std::string submit(const SlurmArraySubmit& s) const;
  /// States of the tasks of `array_ids` that the controller still holds; std::nullopt when
  /// squeue failed (the controller did not answer: try again later). Tasks past MinJobAge are
  /// absent.
  [[nodiscard]] std::optional<SlurmTaskStates> queue(const std::vector<std::string>& array_ids) const;
  /// Final states of `array_ids`' tasks from accounting (only where SlurmConfig::accounting).
  [[nodiscard]] SlurmTaskStates accounting(const std::vector<std::string>& array_ids) const;
  /// `scancel` every task of `array_ids`; false (and `why`) when scancel failed.
  bool cancel(const std::vector<std::string>& array_ids, std::string& why) const;
};

/// `arg` as one word for bash: as it is when it holds only safe characters, else in
/// $'...' with \\, \' and control characters escaped, so that it never spans lines.
[[nodiscard]] std::string shellWord(const std::string& arg);

}  // namespace aerobat::apps
