#include "aerobat/apps/cli.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string_view>

#include "aerobat/core/config.hpp"
#include "aerobat/dds/participant.hpp"

// The command line is parsed by CLI11 (libcli11-dev): each command is a subcommand of one
// CLI::App, and its options are registered by one define*() function below (the table
// kCommands lists them). Every option's value is checked by the helpers of this file as
// CLI11 parses it (trigger_on_parse: of several malformed arguments the first is reported),
// the checks that need the whole line run after parsing, and every CLI11 error becomes one
// core::ConfigError line (main() prints it and exits 2): CLI11 never prints anything itself.

namespace aerobat::apps {
namespace {

using core::ConfigError;

double toDouble(const std::string& flag, const std::string& text) {
  double v = 0.0;
  const auto* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, v);
  if (text.empty() || res.ec != std::errc() || res.ptr != end) {
    throw ConfigError(flag + ": '" + text + "' is not a number");
  }
  return v;
}

/// A number that must be finite (from_chars accepts nan and inf).
double toFiniteDouble(const std::string& flag, const std::string& text) {
  const double v = toDouble(flag, text);
  if (!std::isfinite(v)) throw ConfigError(flag + ": '" + text + "' is not a finite number");
  return v;
}

/// The value of --out: a directory name, never empty (an empty one would write nothing).
std::string outDir(const std::string& flag, const std::string& dir) {
  if (dir.empty()) throw ConfigError(flag + ": empty directory name");
  return dir;
}

long toLong(const std::string& flag, const std::string& text, long lo, long hi) {
  long v = 0;
  const auto* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, v);
  if (text.empty() || res.ec != std::errc() || res.ptr != end) {
    throw ConfigError(flag + ": '" + text + "' is not an integer");
  }
  if (v < lo || v > hi) {
    throw ConfigError(flag + ": " + text + " is out of range (allowed: " + std::to_string(lo) + " to " +
                      std::to_string(hi) + ")");
  }
  return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream is(text);
  while (std::getline(is, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

const std::string& checkSet(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + kv + "': expected key=value (e.g. planner.rate_hz=10)");
  }
  // An empty value would silently restore the built-in default.
  if (kv.find_first_not_of(" \t", eq + 1) == std::string::npos) {
    throw ConfigError("--set '" + kv + "': empty value for " + kv.substr(0, eq) +
                      " (expected key=value with a non-empty value)");
  }
  return kv;
}

/// An empty argument where a command expects a file (e.g. `run ""`): refused here, or it
/// would fail later with an error that names no file.
[[noreturn]] void emptyFileName(const std::string& command, const std::string& usage) {
  throw ConfigError(command + ": empty file name (expected " + usage + ")");
}

/// A partition name or list (sbatch --partition): one word.
std::string slurmWord(const std::string& flag, const std::string& v) {
  if (v.empty() || v.find_first_of(" \t\n") != std::string::npos) {
    throw ConfigError(flag + ": '" + v + "' is not a partition name (one word, e.g. batch or short,long)");
  }
  return v;
}

/// A time limit as sbatch --time takes it: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
std::string slurmTime(const std::string& v) {
  const auto dash = v.find('-');
  const std::string clock = dash == std::string::npos ? v : v.substr(dash + 1);
  const std::string days = dash == std::string::npos ? "" : v.substr(0, dash);
  const auto parts = split(clock, ':');
  bool ok = !clock.empty() && parts.size() <= 3 &&
            days.find_first_not_of("0123456789") == std::string::npos &&
            (dash == std::string::npos || !days.empty());
  for (const auto& p : parts) ok = ok && !p.empty() && p.find_first_not_of("0123456789") == std::string::npos;
  if (!ok) {
    throw ConfigError("--slurm-time: '" + v +
                      "' is not a time limit (allowed: HH:MM:SS, MM:SS, MM, D-HH, D-HH:MM, D-HH:MM:SS)");
  }
  return v;
}

[[noreturn]] void unknownFlag(const std::string& command, const std::string& flag) {
  throw ConfigError(command + ": unknown argument '" + flag + "' (see aerobat --help)");
}

/// `--exec-time injected|measured`: true for measured.
bool execTimeMeasured(const std::string& v) {
  if (v != "injected" && v != "measured") {
    throw ConfigError("--exec-time: '" + v + "' is not allowed (allowed: injected, measured)");
  }
  return v == "measured";
}

// ---- Registering options on a CLI::App ----------------------------------------------------

/// What CLI11 leaves over, in order: the positional arguments and the unknown flags (every
/// command allows extras, so that this file, not CLI11, words the error).
using Rest = std::vector<std::string>;

/// An option with one value: `take(value)` runs when CLI11 parses it, once per occurrence.
void addValue(CLI::App& app, const std::string& flag, const std::string& type, const std::string& help,
              std::function<void(const std::string&)> take) {
  app.add_option(
         flag,
         [take = std::move(take)](const CLI::results_t& values) {
           for (const auto& v : values) take(v);
           return true;
         },
         help)
      ->type_name(type)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->trigger_on_parse();
}

/// A flag: `take(value)` gets "true" for `--flag` and VALUE for `--flag=VALUE`.
void addFlagWithValue(CLI::App& app, const std::string& flag, const std::string& help,
                      std::function<void(const std::string&)> take) {
  app.add_option(
         flag,
         [take = std::move(take)](const CLI::results_t& values) {
           for (const auto& v : values) take(v);
           return true;
         },
         help)
      ->expected(0)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->trigger_on_parse();
}

/// A flag without a value: sets `target` (`--flag=VALUE` is an unknown argument, as it was).
void addFlag(CLI::App& app, const std::string& command, const std::string& flag, const std::string& help,
             bool& target) {
  addFlagWithValue(app, flag, help, [&target, command, flag](const std::string& v) {
    if (v != "true") unknownFlag(command, flag + "=" + v);
    target = true;
  });
}

/// The positional arguments of `command` left in `rest`, in order, each handed to `take`; a
/// leftover flag is unknown, an empty argument an empty file name (`file` says which file).
void eachPositional(const std::string& command, const std::string& file, const Rest& rest,
                    const std::function<void(const std::string&)>& take) {
  for (const auto& a : rest) {
    if (!a.empty() && a[0] == '-') unknownFlag(command, a);
    if (a.empty()) emptyFileName(command, file);
    take(a);
  }
}

// ---- The commands: one define function each ------------------------------------------------
//
// A define function registers a command's options on `app`, bound to state that the returned
// Finish owns; Finish takes what CLI11 left over, runs the checks that need the whole command
// line and returns the parsed command. Adding a command: its struct in cli.hpp (and in the
// CommandLine variant), one define function here, one row in kCommands, one line in main()'s
// Dispatch and in usageText().

using Finish = std::function<CommandLine(const Rest&)>;
using Define = Finish (*)(CLI::App&);

/// `--set key=value`, repeatable, into `sets`.
void addSet(CLI::App& app, std::vector<std::string>& sets, const std::string& help) {
  addValue(app, "--set", "key=value", help, [&sets](const std::string& v) { sets.push_back(checkSet(v)); });
}

Finish defineRun(CLI::App& app) {
  auto r = std::make_shared<RunArgs>();
  addValue(app, "--clock", "realtime|lockstep", "clock of the flight (default realtime)",
           [r](const std::string& v) {
             const auto clock = core::parseEnum(core::kClockKindNames, v);
             if (!clock)
               throw ConfigError("--clock: '" + v + "' is not allowed (allowed: realtime, lockstep)");
             r->clock = *clock;
           });
  addValue(app, "--seed", "N", "random seed (default: the mission's)", [r](const std::string& v) {
    r->seed = static_cast<unsigned long>(toLong("--seed", v, 0, kMaxSeed));
  });
  addValue(app, "--out", "DIR", "write the run's outputs into DIR",
           [r](const std::string& v) { r->out_dir = outDir("--out", v); });
  addSet(app, r->sets, "override a mission key (dotted path, value as YAML); repeatable");
  addValue(
      app, "--inject", "FAULT",
      "overrun:TASK:every=K:ms=M, or a run-time fault KIND:key=value:... (see aerobat --help); repeatable",
      [r](const std::string& v) {
        if (v == "overrun" || v.rfind("overrun:", 0) == 0) {
          r->injections.push_back(parseInjection(v));
        } else {
          r->faults.push_back(parseFaultInjection(v));
        }
      });
  addValue(app, "--exec-time", "injected|measured",
           "lockstep: a task's virtual execution time (default injected)",
           [r](const std::string& v) { r->exec_time_measured = execTimeMeasured(v); });
  addValue(app, "--record-problems", "FILE", "write every planning problem of the flight (JSON Lines)",
           [r](const std::string& v) {
             if (v.empty()) throw ConfigError("--record-problems: empty file name");
             r->record_problems = v;
           });
  addFlag(app, "run", "--no-dds", "publish nothing on DDS", r->no_dds);
  addFlag(app, "run", "--quiet", "print no progress", r->quiet);
  addFlagWithValue(
      app, "--print-wiring", "print the tasks and channels and exit (--print-wiring=mermaid: as a flowchart)",
      [r](const std::string& v) {
        if (v == "true" || v == "text") {
          r->print_wiring = RunArgs::PrintWiring::kText;
        } else if (v == "mermaid") {
          r->print_wiring = RunArgs::PrintWiring::kMermaid;
        } else {
          throw ConfigError("--print-wiring: '" + v + "' is not allowed (allowed: text, mermaid)");
        }
      });
  return [r](const Rest& rest) -> CommandLine {
    bool have_mission = false;
    eachPositional("run", "MISSION.yaml", rest, [&](const std::string& a) {
      if (have_mission) {
        throw ConfigError("run: only one mission file may be given (got '" + r->mission + "' and '" + a +
                          "')");
      }
      r->mission = a;
      have_mission = true;
    });
    if (r->exec_time_measured && r->clock != core::ClockKind::kLockstep) {
      throw ConfigError("--exec-time measured: applies to --clock lockstep only (real time measures itself)");
    }
    return *r;
  };
}

/// A campaign's arguments and what its after-parse checks need to know of the line.
struct CampaignState {
  CampaignArgs args;
  std::vector<std::string> given;        ///< flags --resume does not take, in order
  std::vector<std::string> slurm_flags;  ///< flags only the Slurm backend takes, in order
};

void addCampaignGridOptions(CLI::App& app, const std::shared_ptr<CampaignState>& s) {
  addValue(app, "--runs", "N", "runs per setting (required)", [s](const std::string& v) {
    s->args.runs = toLong("--runs", v, 1, 100'000);
    s->given.emplace_back("--runs");
  });
  addValue(app, "--vary", "key=v1,v2,...",
           "fly every value of a mission key; repeatable (the grid is every combination)",
           [s](const std::string& kv) {
             const auto eq = kv.find('=');
             if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size()) {
               throw ConfigError("--vary '" + kv + "': expected key=v1,v2,... (e.g. sensor=lidar,stereo)");
             }
             auto values = split(kv.substr(eq + 1), ',');
             for (const auto& v : values) {
               if (v.find_first_not_of(" \t") == std::string::npos) {
                 throw ConfigError("--vary '" + kv + "': empty value in the list of " + kv.substr(0, eq));
               }
             }
             s->args.varies.emplace_back(kv.substr(0, eq), values);
             s->given.emplace_back("--vary");
           });
  addValue(app, "--set", "key=value", "override a mission key in every run; repeatable",
           [s](const std::string& v) {
             s->args.sets.push_back(checkSet(v));
             s->given.emplace_back("--set");
           });
  addValue(app, "--out", "DIR", "the campaign's folder (required)", [s](const std::string& v) {
    s->args.out_dir = outDir("--out", v);
    s->given.emplace_back("--out");
  });
  addValue(app, "--seed", "N", "run i of every setting flies seed N + i (default 1)",
           [s](const std::string& v) {
             s->args.seed = static_cast<unsigned long>(toLong("--seed", v, 0, kMaxSeed));
             s->given.emplace_back("--seed");
           });
  addValue(app, "--exec-time", "injected|measured", "passed to every run", [s](const std::string& v) {
    s->args.exec_time_measured = execTimeMeasured(v);
    s->given.emplace_back("--exec-time");
  });
}

void addCampaignBackendOptions(CLI::App& app, const std::shared_ptr<CampaignState>& s) {
  addValue(app, "--jobs", "J", "runs at once (default 1; Slurm: array tasks at once)",
           [s](const std::string& v) {
             s->args.jobs = toLong("--jobs", v, 1, 64);
             s->args.jobs_given = true;
           });
  addValue(app, "--backend", "local|slurm", "child processes here (default) or Slurm job arrays",
           [s](const std::string& v) {
             if (v != "local" && v != "slurm") {
               throw ConfigError("--backend: '" + v + "' is not allowed (allowed: local, slurm)");
             }
             s->args.backend = v == "slurm" ? CampaignArgs::Backend::kSlurm : CampaignArgs::Backend::kLocal;
             if (v == "local") s->given.emplace_back("--backend local");
           });
  addValue(app, "--slurm-partition", "P", "sbatch --partition", [s](const std::string& v) {
    s->args.slurm_partition = slurmWord("--slurm-partition", v);
    s->slurm_flags.emplace_back("--slurm-partition");
  });
  addValue(app, "--slurm-time", "HH:MM:SS", "each run's time limit (sbatch --time)",
           [s](const std::string& v) {
             s->args.slurm_time = slurmTime(v);
             s->slurm_flags.emplace_back("--slurm-time");
           });
  addValue(app, "--slurm-arg", "ARG", "one more sbatch argument; repeatable", [s](const std::string& v) {
    if (v.empty()) throw ConfigError("--slurm-arg: empty argument");
    s->args.slurm_args.push_back(v);
    s->slurm_flags.emplace_back("--slurm-arg");
  });
  addValue(app, "--resume", "DIR", "collect the Slurm campaign in DIR (after its submitting process died)",
           [s](const std::string& v) { s->args.resume_dir = outDir("--resume", v); });
  addFlag(app, "campaign", "--rerun-missing", "with --resume: submit again the runs that left no result",
          s->args.rerun_missing);
}

/// The checks of a whole campaign line (after parsing).
CampaignArgs checkCampaign(CampaignState& s) {
  CampaignArgs& r = s.args;
  if (r.rerun_missing && r.resume_dir.empty())
    throw ConfigError("campaign: --rerun-missing needs --resume DIR");
  if (!r.resume_dir.empty()) {
    // Everything else is the campaign's, recorded in DIR when it was submitted.
    if (!r.mission.empty()) s.given.emplace_back("a mission file");
    if (!s.given.empty()) {
      throw ConfigError(
          "campaign --resume DIR: " + s.given.front() +
          " is not allowed (the campaign's mission and settings are those it was submitted with; "
          "allowed: --rerun-missing, --jobs, --slurm-partition, --slurm-time, --slurm-arg)");
    }
    r.backend = CampaignArgs::Backend::kSlurm;
    return r;
  }
  if (!s.slurm_flags.empty() && r.backend != CampaignArgs::Backend::kSlurm) {
    throw ConfigError("campaign: " + s.slurm_flags.front() + " needs --backend slurm");
  }
  if (r.mission.empty()) throw ConfigError("campaign: a mission file is required");
  if (r.runs == 0) throw ConfigError("campaign: --runs N is required");
  if (r.out_dir.empty()) throw ConfigError("campaign: --out DIR is required");
  // Run i flies seed + i: the last run's seed must be allowed too, or that run fails late.
  const unsigned long last_seed = r.seed + static_cast<unsigned long>(r.runs) - 1;
  if (last_seed > static_cast<unsigned long>(kMaxSeed)) {
    throw ConfigError("campaign: --seed " + std::to_string(r.seed) + " with --runs " +
                      std::to_string(r.runs) + " would use seeds up to " + std::to_string(last_seed) +
                      " (allowed: 0 to " + std::to_string(kMaxSeed) + ")");
  }
  return r;
}

/// A campaign's positional argument: a mission file as given, or a folder's missions, sorted:
/// its `*.mission.yaml` files when it has any (`aerobat worlds generate` writes each world's
/// YAML beside its mission), else its `*.yaml` files.
std::vector<std::string> missionFiles(const std::string& arg) {
  std::error_code ec;
  if (!std::filesystem::is_directory(arg, ec)) return {arg};
  std::vector<std::string> yaml, missions;
  for (const auto& e : std::filesystem::directory_iterator(arg, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    yaml.push_back(e.path().string());
    if (name.size() > 13 && name.ends_with(".mission.yaml")) missions.push_back(e.path().string());
  }
  if (ec) throw ConfigError("campaign: cannot list the folder '" + arg + "' (" + ec.message() + ")");
  std::vector<std::string>& files = missions.empty() ? yaml : missions;
  std::sort(files.begin(), files.end());
  if (files.empty()) throw ConfigError("campaign: the folder '" + arg + "' holds no mission (*.yaml) file");
  return files;
}

Finish defineCampaign(CLI::App& app) {
  auto s = std::make_shared<CampaignState>();
  addCampaignGridOptions(app, s);
  addCampaignBackendOptions(app, s);
  return [s](const Rest& rest) -> CommandLine {
    eachPositional("campaign", "MISSION.yaml", rest, [&](const std::string& a) {
      for (auto& m : missionFiles(a)) s->args.missions.push_back(std::move(m));
    });
    for (std::size_t i = 0; i < s->args.missions.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (s->args.missions[i] == s->args.missions[j]) {
          throw ConfigError("campaign: the mission '" + s->args.missions[i] + "' is given twice");
        }
      }
    }
    if (!s->args.missions.empty()) s->args.mission = s->args.missions.front();
    return checkCampaign(*s);
  };
}

/// The DDS reader options `monitor` and `foxglove` share: --domain, --interface, --duration.
template <typename Args>
void addDdsReaderOptions(CLI::App& app, const std::shared_ptr<Args>& r, const std::string& interface_help) {
  addValue(app, "--domain", "N", "DDS domain (default 0)",
           [r](const std::string& v) { r->domain = toLong("--domain", v, 0, 232); });
  addValue(app, "--interface", "NAME", interface_help, [r](const std::string& v) {
    if (!dds::isValidInterfaceName(v)) {
      throw ConfigError("--interface: '" + v + "' is not an interface name or address (e.g. lo, eth0)");
    }
    r->interface = v;
  });
  addValue(app, "--duration", "S", "stop after S seconds (default: at Ctrl-C)", [r](const std::string& text) {
    r->duration_s = toDouble("--duration", text);
    // Also keeps the end time (now + duration, in ns) far from overflowing.
    if (!(r->duration_s > 0.0 && r->duration_s <= kMaxMonitorDurationS)) {
      throw ConfigError("--duration: '" + text + "' is not allowed (allowed: more than 0 up to " +
                        std::to_string(static_cast<long>(kMaxMonitorDurationS)) +
                        " seconds; leave it out to run until Ctrl-C)");
    }
  });
}

Finish defineMonitor(CLI::App& app) {
  auto r = std::make_shared<MonitorArgs>();
  addDdsReaderOptions(app, r, "network interface or address (default lo)");
  addFlag(app, "monitor", "--once", "print one report and exit", r->once);
  addFlag(app, "monitor", "--json", "print JSON lines instead of the table", r->json);
  addValue(app, "--trace", "FILE", "one CSV row per received sample",
           [r](const std::string& v) { r->trace_path = v; });
  return [r](const Rest& rest) -> CommandLine {
    if (!rest.empty()) unknownFlag("monitor", rest.front());
    return *r;
  };
}

Finish defineFoxglove(CLI::App& app) {
  auto r = std::make_shared<FoxgloveArgs>();
  addDdsReaderOptions(app, r, "DDS network interface or address (default lo)");
  addValue(app, "--port", "P", "WebSocket port on 127.0.0.1 (default 8765; 0: any free port)",
           [r](const std::string& v) { r->port = toLong("--port", v, 0, 65535); });
  return [r](const Rest& rest) -> CommandLine {
    if (!rest.empty()) unknownFlag("foxglove", rest.front());
    return *r;
  };
}

Finish defineRender(CLI::App& app) {
  auto r = std::make_shared<RenderArgs>();
  auto have_pose = std::make_shared<bool>(false);
  addValue(app, "--pose", "x,y,z,yaw", "camera pose: m, m, m, rad (required)",
           [r, have_pose](const std::string& p) {
             const auto parts = split(p, ',');
             if (parts.size() != 4) throw ConfigError("--pose '" + p + "': expected x,y,z,yaw");
             r->x = toFiniteDouble("--pose x", parts[0]);
             r->y = toFiniteDouble("--pose y", parts[1]);
             r->z = toFiniteDouble("--pose z", parts[2]);
             r->yaw = toFiniteDouble("--pose yaw", parts[3]);
             *have_pose = true;
           });
  addValue(app, "--out", "DIR", "where the PNGs go (required)",
           [r](const std::string& v) { r->out_dir = outDir("--out", v); });
  addSet(app, r->sets, "override a camera key (camera.key=value); repeatable");
  return [r, have_pose](const Rest& rest) -> CommandLine {
    eachPositional("render", "WORLD.yaml", rest, [&](const std::string& a) {
      if (!r->world.empty()) throw ConfigError("render: only one world file may be given");
      r->world = a;
    });
    if (r->world.empty()) throw ConfigError("render: a world file is required");
    if (!*have_pose) throw ConfigError("render: --pose x,y,z,yaw is required");
    if (r->out_dir.empty()) throw ConfigError("render: --out DIR is required");
    return *r;
  };
}

Finish defineTrim(CLI::App& app) {
  auto r = std::make_shared<TrimArgs>();
  addValue(app, "--speed", "V", "airspeed, m/s (required)", [r](const std::string& v) {
    r->speed_mps = toFiniteDouble("--speed", v);
    if (!(r->speed_mps > 0.0)) throw ConfigError("--speed: must be > 0 m/s");
  });
  return [r](const Rest& rest) -> CommandLine {
    eachPositional("trim", "AIRFRAME.yaml", rest, [&](const std::string& a) {
      if (!r->airframe.empty()) throw ConfigError("trim: only one airframe file may be given");
      r->airframe = a;
    });
    if (r->airframe.empty()) throw ConfigError("trim: an airframe file is required");
    if (r->speed_mps == 0.0) throw ConfigError("trim: --speed V is required");
    return *r;
  };
}

Finish defineSummarize(CLI::App& /*app*/) {
  return [](const Rest& rest) -> CommandLine {
    if (rest.size() != 1 || rest[0].empty() || rest[0][0] == '-') {
      throw ConfigError("summarize: expected one run folder, DIR (usage: aerobat summarize DIR)");
    }
    return SummarizeArgs{rest[0]};
  };
}

/// `worlds generate --seed S --count N --out DIR [--airframe FILE] [--speed V]`
/// (worlds_command.hpp).
Finish defineWorlds(CLI::App& app) {
  auto r = std::make_shared<WorldsArgs>();
  auto have_count = std::make_shared<bool>(false);
  addValue(app, "--seed", "S", "seed of the first world; world i uses S + i (default 1)",
           [r](const std::string& v) { r->seed = static_cast<unsigned long>(toLong("--seed", v, 0, kMaxSeed)); });
  addValue(app, "--count", "N", "how many worlds (required)", [r, have_count](const std::string& v) {
    r->count = toLong("--count", v, 1, kMaxWorlds);
    *have_count = true;
  });
  addValue(app, "--out", "DIR", "where the worlds, missions and index go (required)",
           [r](const std::string& v) { r->out_dir = outDir("--out", v); });
  addValue(app, "--airframe", "FILE", "airframe of the missions (default config/airframes/edge540.yaml)",
           [r](const std::string& v) {
             if (v.empty()) throw ConfigError("--airframe: empty file name");
             r->airframe = v;
           });
  addValue(app, "--speed", "V", "start.speed of the missions, m/s (default 6); sets the minimum turn radius",
           [r](const std::string& v) {
             r->speed_mps = toFiniteDouble("--speed", v);
             if (!(r->speed_mps >= 1.0 && r->speed_mps <= 30.0)) throw ConfigError("--speed: must be in [1, 30] m/s");
           });
  return [r, have_count](const Rest& rest) -> CommandLine {
    if (rest.empty() || rest.front() != "generate") {
      if (!rest.empty() && !rest.front().empty() && rest.front()[0] == '-') unknownFlag("worlds", rest.front());
      throw ConfigError("worlds: expected the action 'generate' (usage: aerobat worlds generate --seed S --count N --out DIR)");
    }
    if (rest.size() > 1) unknownFlag("worlds generate", rest[1]);
    if (!*have_count) throw ConfigError("worlds generate: --count N is required");
    if (r->out_dir.empty()) throw ConfigError("worlds generate: --out DIR is required");
    if (static_cast<long>(r->seed) + r->count - 1 > kMaxSeed) {
      throw ConfigError("worlds generate: --seed + --count - 1 exceeds " + std::to_string(kMaxSeed));
    }
    return *r;
  };
}

/// One `aerobat` command.
struct CommandSpec {
  const char* name;
  const char* usage;    ///< the usage line of `aerobat NAME --help`, after "aerobat "
  const char* summary;  ///< one line: what it does
  Define define;
};

constexpr CommandSpec kCommands[] = {
    {"run", "run [MISSION.yaml] [OPTIONS]",
     "Fly one mission (default config/missions/default.yaml) in real time or in lockstep.", defineRun},
    {"campaign",
     "campaign MISSION.yaml|FOLDER... --runs N --out DIR [OPTIONS]\n       aerobat campaign --resume DIR [OPTIONS]",
     "Fly every combination of the --vary lists --runs times in lockstep; write table.md and table.json.",
     defineCampaign},
    {"monitor", "monitor [OPTIONS]",
     "Show the DDS topics of a running flight: rates, latency, drops, tasks, events.", defineMonitor},
    {"foxglove", "foxglove [OPTIONS]",
     "Serve the DDS topics of a running flight to Foxglove (WebSocket, ws://127.0.0.1:8765).", defineFoxglove},
    {"render", "render WORLD.yaml --pose x,y,z,yaw --out DIR [OPTIONS]",
     "Write the stereo pair at a pose (left, right, depth, disparity).", defineRender},
    {"trim", "trim AIRFRAME.yaml --speed V", "Print the level-flight trim of an airframe.", defineTrim},
    {"summarize", "summarize DIR", "Rebuild DIR/summary.json from a run that died before writing it.",
     defineSummarize},
    {"worlds", "worlds generate --seed S --count N --out DIR [OPTIONS]",
     "Write N procedural worlds (world i from seed S + i), each with a mission that flies it.", defineWorlds},
};

const CommandSpec* findCommand(std::string_view name) {
  for (const auto& c : kCommands) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

/// `aerobat CMD --help`: thrown by the help flag as soon as it is parsed.
struct HelpRequested {};

/// CLI11's usage line replaced by the command's own (its positionals are not CLI11 options).
class UsageFormatter : public CLI::Formatter {
 public:
  explicit UsageFormatter(std::string usage) : usage_(std::move(usage)) {}
  std::string make_usage(const CLI::App* /*app*/, std::string /*name*/) const override {
    return "usage: aerobat " + usage_ + "\n";
  }

 private:
  std::string usage_;
};

/// A CLI11 error as one line (its text names the option).
ConfigError oneLine(const std::string& command, const CLI::Error& e) {
  std::string what = e.what();
  std::replace(what.begin(), what.end(), '\n', ' ');
  // ArgumentMismatch: "--out: 1 required DIR missing" when the line ends after a flag.
  const auto colon = what.find(": ");
  if (colon != std::string::npos && what.find(" required ") != std::string::npos && what.size() >= 8 &&
      what.compare(what.size() - 8, 8, " missing") == 0) {
    return ConfigError(what.substr(0, colon) + ": missing value");
  }
  return ConfigError(command + ": " + what);
}

/// Parses `args` (after the command's name) with `app`, on which `define` registered the
/// command's options; every error is a ConfigError.
CommandLine parseWith(CLI::App& app, const CommandSpec& spec, const std::vector<std::string>& args) {
  const Finish finish = spec.define(app);
  app.allow_extras();
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes the last first
  try {
    app.parse(reversed);
  } catch (const CLI::Error& e) {
    throw oneLine(spec.name, e);
  }
  return finish(app.remaining(false));
}

/// One command parsed without the help flag (parseRunArgs() & co.: `--help` is unknown there).
CommandLine parseAlone(const char* name, const std::vector<std::string>& args) {
  const CommandSpec* spec = findCommand(name);
  CLI::App app{spec->summary, name};
  app.set_help_flag();
  return parseWith(app, *spec, args);
}

/// The `aerobat` application: one subcommand per command of kCommands, each with -h/--help.
std::unique_ptr<CLI::App> makeApp() {
  auto app =
      std::make_unique<CLI::App>("aerobat — real-time autonomy for aerobatic fixed-wing UAVs", "aerobat");
  app->set_help_flag();
  for (const auto& c : kCommands) {
    CLI::App* sub = app->add_subcommand(c.name, c.summary);
    sub->formatter(std::make_shared<UsageFormatter>(c.usage));
    sub->add_option(
           "-h,--help", [](const CLI::results_t&) -> bool { throw HelpRequested{}; },
           "print this help and exit")
        ->expected(0)
        ->trigger_on_parse();
  }
  return app;
}

}  // namespace

OverrunInjection parseInjection(const std::string& text) {
  const std::string what = "--inject '" + text + "'";
  const auto parts = split(text, ':');
  if (parts.size() != 4 || parts[0] != "overrun") {
    throw ConfigError(what + ": expected overrun:TASK:every=K:ms=M");
  }
  OverrunInjection inj;
  inj.task = parts[1];
  if (inj.task.empty()) throw ConfigError(what + ": empty task name");
  if (parts[2].rfind("every=", 0) != 0) throw ConfigError(what + ": expected every=K as the third field");
  if (parts[3].rfind("ms=", 0) != 0) throw ConfigError(what + ": expected ms=M as the fourth field");
  inj.every = toLong(what + " every", parts[2].substr(6), 1, 1'000'000'000);
  inj.extra_ms = toDouble(what + " ms", parts[3].substr(3));
  if (!(inj.extra_ms > 0.0 && inj.extra_ms <= 10'000.0)) {
    throw ConfigError(what + ": ms must be in (0, 10000]");
  }
  return inj;
}

core::FaultSpec parseFaultInjection(const std::string& text) {
  try {
    return core::parseFault(text);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    // An unknown kind: overrun is allowed too.
    const std::string unknown = "(allowed: ";
    const auto at = what.find(unknown);
    if (what.find("': unknown fault '") != std::string::npos && at != std::string::npos) {
      throw ConfigError("--inject " + what.substr(0, at + unknown.size()) + "overrun, " +
                        what.substr(at + unknown.size()));
    }
    throw ConfigError("--inject " + what);
  }
}

RunArgs parseRunArgs(const std::vector<std::string>& args) {
  return std::get<RunArgs>(parseAlone("run", args));
}

CampaignArgs parseCampaignArgs(const std::vector<std::string>& args) {
  return std::get<CampaignArgs>(parseAlone("campaign", args));
}

MonitorArgs parseMonitorArgs(const std::vector<std::string>& args) {
  return std::get<MonitorArgs>(parseAlone("monitor", args));
}

FoxgloveArgs parseFoxgloveArgs(const std::vector<std::string>& args) {
  return std::get<FoxgloveArgs>(parseAlone("foxglove", args));
}

RenderArgs parseRenderArgs(const std::vector<std::string>& args) {
  return std::get<RenderArgs>(parseAlone("render", args));
}

TrimArgs parseTrimArgs(const std::vector<std::string>& args) {
  return std::get<TrimArgs>(parseAlone("trim", args));
}

SummarizeArgs parseSummarizeArgs(const std::vector<std::string>& args) {
  return std::get<SummarizeArgs>(parseAlone("summarize", args));
}

WorldsArgs parseWorldsArgs(const std::vector<std::string>& args) {
  return std::get<WorldsArgs>(parseAlone("worlds", args));
}

CommandLine parseCommandLine(int argc, const char* const* argv) {
  const std::vector<std::string> all(argv + 1, argv + std::max(argc, 1));
  if (all.empty()) return HelpArgs{.requested = false, .text = {}};
  const auto app = makeApp();
  const std::string& command = all[0];
  if (command == "--help" || command == "-h" || command == "help") {
    // `aerobat help CMD`: that command's help.
    const CommandSpec* spec = command == "help" && all.size() >= 2 ? findCommand(all[1]) : nullptr;
    if (spec != nullptr) {
      CLI::App* sub = app->get_subcommand(spec->name);
      (void)spec->define(*sub);
      return HelpArgs{.requested = true, .text = sub->help()};
    }
    return HelpArgs{};
  }
  const CommandSpec* spec = findCommand(command);
  if (spec == nullptr) throw ConfigError("unknown command '" + command + "' (see aerobat --help)");
  CLI::App* sub = app->get_subcommand(command);
  try {
    return parseWith(*sub, *spec, std::vector<std::string>(all.begin() + 1, all.end()));
  } catch (const HelpRequested&) {
    return HelpArgs{.requested = true, .text = sub->help()};
  }
}

const char* usageText() {
  return R"(aerobat — real-time autonomy for aerobatic fixed-wing UAVs

usage:
  aerobat run [MISSION.yaml] [--clock realtime|lockstep] [--seed N] [--out DIR]
              [--set key=value]... [--inject overrun:TASK:every=K:ms=M]... [--inject FAULT]...
              [--no-dds] [--quiet] [--record-problems FILE] [--print-wiring[=text|mermaid]]
              [--exec-time injected|measured]
  aerobat campaign MISSION.yaml|FOLDER... --runs N [--vary key=v1,v2,...]... [--set key=value]...
              [--jobs J] [--seed N] [--exec-time injected|measured] --out DIR
              [--backend local|slurm] [--slurm-partition P] [--slurm-time HH:MM:SS] [--slurm-arg ARG]...
  aerobat campaign --resume DIR [--rerun-missing] [--slurm-time HH:MM:SS] ...
  aerobat monitor [--domain N] [--interface NAME] [--duration S] [--once] [--json] [--trace FILE]
  aerobat foxglove [--domain N] [--interface NAME] [--port P] [--duration S]
  aerobat render WORLD.yaml --pose x,y,z,yaw --out DIR [--set camera.key=value]...
  aerobat trim AIRFRAME.yaml --speed V
  aerobat summarize DIR
  aerobat worlds generate --seed S --count N --out DIR [--airframe FILE] [--speed V]
  aerobat COMMAND --help    (or aerobat help COMMAND): the command's options

`run` without a mission flies config/missions/default.yaml in real time.
`run --out DIR` writes trajectory.csv, plans.csv and events.jsonl while it flies (run.json at
the start; summary.json, timing.csv, map.bt, report.svg at the end). A run stopped by SIGINT,
SIGTERM, SIGHUP or SIGQUIT writes its outputs and exits 128 + the signal (130, 143, 129, 131).
`summarize DIR` rebuilds DIR/summary.json from a run that died before writing it (outcome
`incomplete` unless its events say how it ended).
`worlds generate` writes N procedural worlds (PGM + map_server YAML, a mission with `tags:`,
the route's centre line) and index.md into DIR; world i uses seed S + i alone.
`run --inject FAULT` injects a run-time fault (T, S in s of flight time, A in m/s², G in rad/s,
M in ms), as the mission key `faults: [FAULT, ...]` does: camera_blackout:at=T:for=S,
imu_spike:at=T:accel=A:gyro=G, imu_bias_step:at=T:accel=A:gyro=G, frame_delay:at=T:for=S:ms=M,
lidar_dropout:at=T:for=S, planner_infeasible:at=T:cycles=K, sim_stall:at=T:ms=M. Each writes a
`fault` event when it starts and when it ends. `--set faults=F1;F2` or `--vary faults=F1,F2,none`
sweep them (`;` joins several faults into one value).
`run --record-problems FILE` writes every planning problem of the flight (JSON Lines) for
replay by tests and benchmarks.
`--exec-time measured` (lockstep): each task's virtual execution time is the CPU time its
step took here, so slow steps miss deadlines as in real time (not bit-identical; tasks sharing
a CPU are not modelled). The default, `injected`, counts only `--inject` time.
`campaign --backend slurm` submits the runs as Slurm job arrays (one run per array task) and
waits for them; `--resume DIR` collects such a campaign after its submitting process died, and
`--rerun-missing` submits again the runs that left no result.
`foxglove` serves the DDS topics to Foxglove (Open connection -> Foxglove WebSocket ->
ws://127.0.0.1:8765) until Ctrl-C; it listens on 127.0.0.1 only.
`run --print-wiring` prints the mission's tasks and channels (who produces and who consumes
each) and exits without flying; `=mermaid` prints the same graph as a Mermaid flowchart.
)";
}

}  // namespace aerobat::apps
