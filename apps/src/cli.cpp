#include "aerobat/apps/cli.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "aerobat/core/config.hpp"
#include "aerobat/dds/participant.hpp"

namespace aerobat::apps {
namespace {

using core::ConfigError;

/// Walks an argument list; values of flags are taken with value().
class ArgCursor {
 public:
  explicit ArgCursor(const std::vector<std::string>& args) : args_(args) {}
  [[nodiscard]] bool done() const { return i_ >= args_.size(); }
  const std::string& next() { return args_[i_++]; }
  const std::string& value(const std::string& flag) {
    if (done()) throw ConfigError(flag + ": missing value");
    return next();
  }

 private:
  const std::vector<std::string>& args_;
  std::size_t i_ = 0;
};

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
const std::string& outDir(ArgCursor& c, const std::string& flag) {
  const std::string& dir = c.value(flag);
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

void checkSet(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + kv + "': expected key=value (e.g. planner.rate_hz=10)");
  }
  // An empty value would silently restore the built-in default.
  if (kv.find_first_not_of(" \t", eq + 1) == std::string::npos) {
    throw ConfigError("--set '" + kv + "': empty value for " + kv.substr(0, eq) +
                      " (expected key=value with a non-empty value)");
  }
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
  bool ok = !clock.empty() && parts.size() <= 3 && days.find_first_not_of("0123456789") == std::string::npos &&
            (dash == std::string::npos || !days.empty());
  for (const auto& p : parts) ok = ok && !p.empty() && p.find_first_not_of("0123456789") == std::string::npos;
  if (!ok) {
    throw ConfigError("--slurm-time: '" + v + "' is not a time limit (allowed: HH:MM:SS, MM:SS, MM, D-HH, D-HH:MM, D-HH:MM:SS)");
  }
  return v;
}

[[noreturn]] void unknownFlag(const std::string& command, const std::string& flag) {
  throw ConfigError(command + ": unknown argument '" + flag + "' (see aerobat --help)");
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

namespace {

/// `--exec-time injected|measured`: true for measured.
bool execTimeMeasured(const std::string& v) {
  if (v != "injected" && v != "measured") {
    throw ConfigError("--exec-time: '" + v + "' is not allowed (allowed: injected, measured)");
  }
  return v == "measured";
}

}  // namespace

core::FaultSpec parseFaultInjection(const std::string& text) {
  try {
    return core::parseFault(text);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    // An unknown kind: overrun is allowed too.
    const std::string unknown = "(allowed: ";
    const auto at = what.find(unknown);
    if (what.find("': unknown fault '") != std::string::npos && at != std::string::npos) {
      throw ConfigError("--inject " + what.substr(0, at + unknown.size()) + "overrun, " + what.substr(at + unknown.size()));
    }
    throw ConfigError("--inject " + what);
  }
}

RunArgs parseRunArgs(const std::vector<std::string>& args) {
  RunArgs r;
  ArgCursor c(args);
  bool have_mission = false;
  while (!c.done()) {
    const std::string& a = c.next();
    if (a == "--clock") {
      const std::string& v = c.value(a);
      const auto clock = core::parseEnum(core::kClockKindNames, v);
      if (!clock) throw ConfigError("--clock: '" + v + "' is not allowed (allowed: realtime, lockstep)");
      r.clock = *clock;
    } else if (a == "--seed") {
      r.seed = static_cast<unsigned long>(toLong(a, c.value(a), 0, kMaxSeed));
    } else if (a == "--out") {
      r.out_dir = outDir(c, a);
    } else if (a == "--record-problems") {
      r.record_problems = c.value(a);
      if (r.record_problems.empty()) throw ConfigError(a + ": empty file name");
    } else if (a == "--set") {
      r.sets.push_back(c.value(a));
      checkSet(r.sets.back());
    } else if (a == "--inject") {
      const std::string& v = c.value(a);
      if (v == "overrun" || v.rfind("overrun:", 0) == 0) {
        r.injections.push_back(parseInjection(v));
      } else {
        r.faults.push_back(parseFaultInjection(v));
      }
    } else if (a == "--exec-time") {
      r.exec_time_measured = execTimeMeasured(c.value(a));
    } else if (a == "--no-dds") {
      r.no_dds = true;
    } else if (a == "--print-wiring" || a == "--print-wiring=text") {
      r.print_wiring = RunArgs::PrintWiring::kText;
    } else if (a == "--print-wiring=mermaid") {
      r.print_wiring = RunArgs::PrintWiring::kMermaid;
    } else if (a.rfind("--print-wiring=", 0) == 0) {
      throw ConfigError("--print-wiring: '" + a.substr(15) + "' is not allowed (allowed: text, mermaid)");
    } else if (a == "--quiet") {
      r.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      unknownFlag("run", a);
    } else if (a.empty()) {
      emptyFileName("run", "MISSION.yaml");
    } else if (!have_mission) {
      r.mission = a;
      have_mission = true;
    } else {
      throw ConfigError("run: only one mission file may be given (got '" + r.mission + "' and '" + a + "')");
    }
  }
  if (r.exec_time_measured && r.clock != core::ClockKind::kLockstep) {
    throw ConfigError("--exec-time measured: applies to --clock lockstep only (real time measures itself)");
  }
  return r;
}

CampaignArgs parseCampaignArgs(const std::vector<std::string>& args) {
  CampaignArgs r;
  ArgCursor c(args);
  std::vector<std::string> given;        // flags --resume does not take
  std::vector<std::string> slurm_flags;  // flags only the Slurm backend takes
  while (!c.done()) {
    const std::string& a = c.next();
    if (a == "--runs") {
      r.runs = toLong(a, c.value(a), 1, 100'000);
    } else if (a == "--vary") {
      const std::string& kv = c.value(a);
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
      r.varies.emplace_back(kv.substr(0, eq), values);
    } else if (a == "--set") {
      r.sets.push_back(c.value(a));
      checkSet(r.sets.back());
    } else if (a == "--jobs") {
      r.jobs = toLong(a, c.value(a), 1, 64);
      r.jobs_given = true;
    } else if (a == "--exec-time") {
      r.exec_time_measured = execTimeMeasured(c.value(a));
    } else if (a == "--out") {
      r.out_dir = outDir(c, a);
    } else if (a == "--seed") {
      r.seed = static_cast<unsigned long>(toLong(a, c.value(a), 0, kMaxSeed));
    } else if (a == "--backend") {
      const std::string& v = c.value(a);
      if (v != "local" && v != "slurm") throw ConfigError("--backend: '" + v + "' is not allowed (allowed: local, slurm)");
      r.backend = v == "slurm" ? CampaignArgs::Backend::kSlurm : CampaignArgs::Backend::kLocal;
      if (v == "local") given.push_back("--backend local");
    } else if (a == "--slurm-partition") {
      r.slurm_partition = slurmWord(a, c.value(a));
      slurm_flags.push_back(a);
    } else if (a == "--slurm-time") {
      r.slurm_time = slurmTime(c.value(a));
      slurm_flags.push_back(a);
    } else if (a == "--slurm-arg") {
      r.slurm_args.push_back(c.value(a));
      if (r.slurm_args.back().empty()) throw ConfigError("--slurm-arg: empty argument");
      slurm_flags.push_back(a);
    } else if (a == "--resume") {
      r.resume_dir = outDir(c, a);
    } else if (a == "--rerun-missing") {
      r.rerun_missing = true;
    } else if (!a.empty() && a[0] == '-') {
      unknownFlag("campaign", a);
    } else if (a.empty()) {
      emptyFileName("campaign", "MISSION.yaml");
    } else if (r.mission.empty()) {
      r.mission = a;
    } else {
      throw ConfigError("campaign: only one mission file may be given");
    }
    if (a == "--runs" || a == "--vary" || a == "--set" || a == "--out" || a == "--seed" || a == "--exec-time") {
      given.push_back(a);
    }
  }
  if (r.rerun_missing && r.resume_dir.empty()) throw ConfigError("campaign: --rerun-missing needs --resume DIR");
  if (!r.resume_dir.empty()) {
    // Everything else is the campaign's, recorded in DIR when it was submitted.
    if (!r.mission.empty()) given.push_back("a mission file");
    if (!given.empty()) {
      throw ConfigError("campaign --resume DIR: " + given.front() +
                        " is not allowed (the campaign's mission and settings are those it was submitted with; "
                        "allowed: --rerun-missing, --jobs, --slurm-partition, --slurm-time, --slurm-arg)");
    }
    r.backend = CampaignArgs::Backend::kSlurm;
    return r;
  }
  if (!slurm_flags.empty() && r.backend != CampaignArgs::Backend::kSlurm) {
    throw ConfigError("campaign: " + slurm_flags.front() + " needs --backend slurm");
  }
  if (r.mission.empty()) throw ConfigError("campaign: a mission file is required");
  if (r.runs == 0) throw ConfigError("campaign: --runs N is required");
  if (r.out_dir.empty()) throw ConfigError("campaign: --out DIR is required");
  // Run i flies seed + i: the last run's seed must be allowed too, or that run fails late.
  const unsigned long last_seed = r.seed + static_cast<unsigned long>(r.runs) - 1;
  if (last_seed > static_cast<unsigned long>(kMaxSeed)) {
    throw ConfigError("campaign: --seed " + std::to_string(r.seed) + " with --runs " + std::to_string(r.runs) +
                      " would use seeds up to " + std::to_string(last_seed) + " (allowed: 0 to " +
                      std::to_string(kMaxSeed) + ")");
  }
  return r;
}

MonitorArgs parseMonitorArgs(const std::vector<std::string>& args) {
  MonitorArgs r;
  ArgCursor c(args);
  while (!c.done()) {
    const std::string& a = c.next();
    if (a == "--domain") {
      r.domain = toLong(a, c.value(a), 0, 232);
    } else if (a == "--interface") {
      r.interface = c.value(a);
      if (!dds::isValidInterfaceName(r.interface)) {
        throw ConfigError("--interface: '" + r.interface + "' is not an interface name or address (e.g. lo, eth0)");
      }
    } else if (a == "--duration") {
      const std::string& text = c.value(a);
      r.duration_s = toDouble(a, text);
      // Also keeps the end time (now + duration, in ns) far from overflowing.
      if (!(r.duration_s > 0.0 && r.duration_s <= kMaxMonitorDurationS)) {
        throw ConfigError("--duration: '" + text + "' is not allowed (allowed: more than 0 up to " +
                          std::to_string(static_cast<long>(kMaxMonitorDurationS)) +
                          " seconds; leave it out to run until Ctrl-C)");
      }
    } else if (a == "--once") {
      r.once = true;
    } else if (a == "--json") {
      r.json = true;
    } else if (a == "--trace") {
      r.trace_path = c.value(a);
    } else {
      unknownFlag("monitor", a);
    }
  }
  return r;
}

RenderArgs parseRenderArgs(const std::vector<std::string>& args) {
  RenderArgs r;
  ArgCursor c(args);
  bool have_pose = false;
  while (!c.done()) {
    const std::string& a = c.next();
    if (a == "--pose") {
      const std::string& p = c.value(a);
      const auto parts = split(p, ',');
      if (parts.size() != 4) throw ConfigError("--pose '" + p + "': expected x,y,z,yaw");
      r.x = toFiniteDouble("--pose x", parts[0]);
      r.y = toFiniteDouble("--pose y", parts[1]);
      r.z = toFiniteDouble("--pose z", parts[2]);
      r.yaw = toFiniteDouble("--pose yaw", parts[3]);
      have_pose = true;
    } else if (a == "--out") {
      r.out_dir = outDir(c, a);
    } else if (a == "--set") {
      r.sets.push_back(c.value(a));
      checkSet(r.sets.back());
    } else if (!a.empty() && a[0] == '-') {
      unknownFlag("render", a);
    } else if (a.empty()) {
      emptyFileName("render", "WORLD.yaml");
    } else if (r.world.empty()) {
      r.world = a;
    } else {
      throw ConfigError("render: only one world file may be given");
    }
  }
  if (r.world.empty()) throw ConfigError("render: a world file is required");
  if (!have_pose) throw ConfigError("render: --pose x,y,z,yaw is required");
  if (r.out_dir.empty()) throw ConfigError("render: --out DIR is required");
  return r;
}

TrimArgs parseTrimArgs(const std::vector<std::string>& args) {
  TrimArgs r;
  ArgCursor c(args);
  while (!c.done()) {
    const std::string& a = c.next();
    if (a == "--speed") {
      r.speed_mps = toFiniteDouble(a, c.value(a));
      if (!(r.speed_mps > 0.0)) throw ConfigError("--speed: must be > 0 m/s");
    } else if (!a.empty() && a[0] == '-') {
      unknownFlag("trim", a);
    } else if (a.empty()) {
      emptyFileName("trim", "AIRFRAME.yaml");
    } else if (r.airframe.empty()) {
      r.airframe = a;
    } else {
      throw ConfigError("trim: only one airframe file may be given");
    }
  }
  if (r.airframe.empty()) throw ConfigError("trim: an airframe file is required");
  if (r.speed_mps == 0.0) throw ConfigError("trim: --speed V is required");
  return r;
}

SummarizeArgs parseSummarizeArgs(const std::vector<std::string>& args) {
  if (args.size() != 1 || args[0].empty() || args[0][0] == '-') {
    throw ConfigError("summarize: expected one run folder, DIR (usage: aerobat summarize DIR)");
  }
  return SummarizeArgs{args[0]};
}

CommandLine parseCommandLine(int argc, const char* const* argv) {
  const std::vector<std::string> all(argv + 1, argv + std::max(argc, 1));
  if (all.empty()) return HelpArgs{.requested = false};
  const std::string& command = all[0];
  if (command == "--help" || command == "-h" || command == "help") return HelpArgs{};
  const std::vector<std::string> args(all.begin() + 1, all.end());
  if (command == "run") return parseRunArgs(args);
  if (command == "render") return parseRenderArgs(args);
  if (command == "trim") return parseTrimArgs(args);
  if (command == "monitor") return parseMonitorArgs(args);
  if (command == "campaign") return parseCampaignArgs(args);
  if (command == "summarize") {
    if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) return HelpArgs{};
    return parseSummarizeArgs(args);
  }
  throw ConfigError("unknown command '" + command + "' (see aerobat --help)");
}

const char* usageText() {
  return R"(aerobat — real-time autonomy for aerobatic fixed-wing UAVs

usage:
  aerobat run [MISSION.yaml] [--clock realtime|lockstep] [--seed N] [--out DIR]
              [--set key=value]... [--inject overrun:TASK:every=K:ms=M]... [--inject FAULT]...
              [--no-dds] [--quiet] [--record-problems FILE] [--print-wiring[=text|mermaid]]
              [--exec-time injected|measured]
  aerobat campaign MISSION.yaml --runs N [--vary key=v1,v2,...]... [--set key=value]...
              [--jobs J] [--seed N] [--exec-time injected|measured] --out DIR
              [--backend local|slurm] [--slurm-partition P] [--slurm-time HH:MM:SS] [--slurm-arg ARG]...
  aerobat campaign --resume DIR [--rerun-missing] [--slurm-time HH:MM:SS] ...
  aerobat monitor [--domain N] [--interface NAME] [--duration S] [--once] [--json] [--trace FILE]
  aerobat render WORLD.yaml --pose x,y,z,yaw --out DIR [--set camera.key=value]...
  aerobat trim AIRFRAME.yaml --speed V
  aerobat summarize DIR

`run` without a mission flies config/missions/default.yaml in real time.
`run --out DIR` writes trajectory.csv, plans.csv and events.jsonl while it flies (run.json at
the start; summary.json, timing.csv, map.bt, report.svg at the end). A run stopped by SIGINT,
SIGTERM, SIGHUP or SIGQUIT writes its outputs and exits 128 + the signal (130, 143, 129, 131).
`summarize DIR` rebuilds DIR/summary.json from a run that died before writing it (outcome
`incomplete` unless its events say how it ended).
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
`run --print-wiring` prints the mission's tasks and channels (who produces and who consumes
each) and exits without flying; `=mermaid` prints the same graph as a Mermaid flowchart.
)";
}

}  // namespace aerobat::apps
