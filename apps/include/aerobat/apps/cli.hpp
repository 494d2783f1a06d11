#pragma once
/// \file cli.hpp
/// Command-line contract of the `aerobat` executable (DESIGN.md §5). Parsing only (CLI11
/// underneath, apps/src/cli.cpp): every malformed argument throws core::ConfigError with a
/// one-line message before anything runs.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "aerobat/core/fault_spec.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::apps {

/// Largest seed a run accepts (`--seed`, and `--seed` + runs - 1 of a campaign).
inline constexpr long kMaxSeed = 2'000'000'000;
/// Longest `monitor --duration`, s (a week; without --duration it runs until Ctrl-C).
inline constexpr double kMaxMonitorDurationS = 7.0 * 24.0 * 3600.0;

/// `--inject overrun:TASK:every=K:ms=M`: task TASK spends M extra ms on every K-th cycle.
struct OverrunInjection {
  std::string task;
  long every = 0;
  double extra_ms = 0.0;
};

struct RunArgs {
  std::string mission = "config/missions/default.yaml";
  core::ClockKind clock = core::ClockKind::kRealtime;
  std::optional<unsigned long> seed;
  std::string out_dir;             ///< empty: no output files
  std::string record_problems;     ///< --record-problems FILE: the planning problems (problem_log.hpp); empty: none
  std::vector<std::string> sets;   ///< key=value overrides, in order
  std::vector<OverrunInjection> injections;
  /// --exec-time measured (lockstep only): a task's virtual execution time is its measured
  /// step time (middleware::ExecTime::kMeasured) instead of the injected time alone.
  bool exec_time_measured = false;
  /// --inject KIND:key=value:... (core/fault_spec.hpp): added to the mission's `faults`.
  std::vector<core::FaultSpec> faults;
  bool no_dds = false;
  bool quiet = false;
  /// --print-wiring[=text|mermaid]: print the stack's wiring and exit without flying.
  enum class PrintWiring : std::uint8_t { kNone, kText, kMermaid } print_wiring = PrintWiring::kNone;
};

struct CampaignArgs {
  std::string mission;  ///< the first (or only) mission file
  /// Every mission file, in order (a folder given on the command line is expanded to its
  /// `*.yaml` files, sorted): more than one makes a campaign per mission (campaign_command.hpp).
  std::vector<std::string> missions;
  long runs = 0;
  std::vector<std::pair<std::string, std::vector<std::string>>> varies;  ///< key -> values
  std::vector<std::string> sets;
  long jobs = 1;
  bool jobs_given = false;  ///< --jobs was given (Slurm: at most J array tasks run at once)
  bool exec_time_measured = false;  ///< --exec-time measured: passed to every run
  std::string out_dir;
  unsigned long seed = 1;  ///< seed of run i is seed + i
  /// --backend: the runs as child processes here (a pool of --jobs), or as Slurm job arrays.
  enum class Backend : std::uint8_t { kLocal, kSlurm } backend = Backend::kLocal;
  std::string slurm_partition;          ///< --slurm-partition P (sbatch --partition); empty: the default
  std::string slurm_time;               ///< --slurm-time T: each run's time limit (sbatch --time)
  std::vector<std::string> slurm_args;  ///< --slurm-arg ARG: more sbatch arguments, in order
  std::string resume_dir;               ///< --resume DIR: collect the Slurm campaign in DIR
  bool rerun_missing = false;           ///< --rerun-missing (with --resume): submit the runs without outputs
};

struct MonitorArgs {
  long domain = 0;
  std::string interface = "lo";  ///< the mission's dds.interface (DESIGN.md §6)
  double duration_s = 0.0;  ///< 0: until Ctrl-C
  bool once = false;
  bool json = false;
  std::string trace_path;  ///< --trace FILE: one CSV row per received sample; empty: none
};

/// `aerobat foxglove` (foxglove_command.hpp).
struct FoxgloveArgs {
  long domain = 0;
  std::string interface = "lo";  ///< the DDS interface, as for monitor
  long port = 8765;              ///< WebSocket port on 127.0.0.1 (0: any free port)
  double duration_s = 0.0;       ///< 0: until Ctrl-C / SIGTERM
};

struct RenderArgs {
  std::string world;
  double x = 0, y = 0, z = 0, yaw = 0;
  std::string out_dir;
  std::vector<std::string> sets;  ///< camera.* overrides
};

struct TrimArgs {
  std::string airframe;
  double speed_mps = 0.0;
};

/// `aerobat --help` (or `help`, `-h`): the overview on stdout, exit 0; `aerobat CMD --help`
/// (or `-h`, `aerobat help CMD`): that command's usage and options on stdout, exit 0; `aerobat`
/// with no arguments: the overview on stderr, exit 2.
struct HelpArgs {
  bool requested = true;  ///< false: no arguments at all
  std::string text;       ///< what to print; empty: the overview, usageText()
};

struct SummarizeArgs {
  std::string dir;
};

/// Most worlds one `worlds generate` writes.
inline constexpr long kMaxWorlds = 10'000;

/// `aerobat worlds generate` (worlds_command.hpp).
struct WorldsArgs {
  unsigned long seed = 1;  ///< world i uses seed + i
  long count = 1;
  std::string out_dir;
  std::string airframe = "config/airframes/edge540.yaml";
  double speed_mps = 6.0;  ///< start.speed of the missions; sets the minimum turn radius
};

/// A parsed command line: which command, with its arguments.
using CommandLine = std::variant<HelpArgs, RunArgs, CampaignArgs, MonitorArgs, RenderArgs, TrimArgs, SummarizeArgs,
                                 WorldsArgs, FoxgloveArgs>;

/// Parse the whole command line (`argv[0]` is the program; argc >= 1). Parsing only, nothing
/// runs: an unknown command or a malformed argument throws core::ConfigError with a one-line
/// message. The `aerobat` executable's main() and the command-line fuzz target call this.
[[nodiscard]] CommandLine parseCommandLine(int argc, const char* const* argv);

/// Parse helpers, public for tests.
[[nodiscard]] RunArgs parseRunArgs(const std::vector<std::string>& args);
[[nodiscard]] CampaignArgs parseCampaignArgs(const std::vector<std::string>& args);
[[nodiscard]] MonitorArgs parseMonitorArgs(const std::vector<std::string>& args);
[[nodiscard]] FoxgloveArgs parseFoxgloveArgs(const std::vector<std::string>& args);
[[nodiscard]] RenderArgs parseRenderArgs(const std::vector<std::string>& args);
[[nodiscard]] TrimArgs parseTrimArgs(const std::vector<std::string>& args);
[[nodiscard]] SummarizeArgs parseSummarizeArgs(const std::vector<std::string>& args);
/// The arguments after `worlds` (`generate --seed S --count N --out DIR ...`).
[[nodiscard]] WorldsArgs parseWorldsArgs(const std::vector<std::string>& args);
[[nodiscard]] OverrunInjection parseInjection(const std::string& text);
/// One `--inject` value that is not an overrun: a fault (core::parseFault), its error said as
/// `--inject 'TEXT': ...`.
[[nodiscard]] core::FaultSpec parseFaultInjection(const std::string& text);

/// The usage text printed by `aerobat --help`.
[[nodiscard]] const char* usageText();

}  // namespace aerobat::apps
