#include "aerobat/apps/campaign_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "aerobat/apps/json_writer.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/core/config.hpp"

extern char** environ;

namespace aerobat::apps {
namespace {

std::atomic<bool> g_campaign_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onCampaignSignal(int) { g_campaign_interrupted.store(true); }

/// SIGINT/SIGTERM set a flag for as long as this object lives. No SA_RESTART: a blocked
/// waitpid() returns EINTR so the campaign can pass the signal on to its runs.
class CampaignSignalGuard {
 public:
  CampaignSignalGuard() {
    g_campaign_interrupted.store(false);
    struct sigaction sa {};
    sa.sa_handler = onCampaignSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~CampaignSignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  CampaignSignalGuard(const CampaignSignalGuard&) = delete;
  CampaignSignalGuard& operator=(const CampaignSignalGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

using Clock = std::chrono::steady_clock;

struct Job {
  std::size_t cell = 0;
  std::size_t run = 0;
  unsigned long seed = 0;
  std::filesystem::path dir;
};

struct Running {
  Job job;
  Clock::time_point started;
};

std::string cellLabel(const CampaignCell& cell) {
  if (cell.empty()) return "all";
  std::string s;
  for (const auto& [k, v] : cell) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

std::vector<std::string> runArguments(const CampaignArgs& args, const CampaignCell& cell, const Job& job) {
  std::vector<std::string> a = {"aerobat", "run", args.mission, "--clock", "lockstep", "--seed",
                                std::to_string(job.seed), "--out", job.dir.string(), "--quiet", "--no-dds"};
  for (const auto& s : args.sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  for (const auto& [k, v] : cell) {
    a.push_back("--set");
    a.push_back(k + "=" + v);
  }
  return a;
}

/// Start one `aerobat run` child with stdout and stderr in DIR/run.log. Throws on failure.
pid_t spawnRun(const std::filesystem::path& exe, const std::vector<std::string>& argv_strings,
               const std::filesystem::path& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  std::vector<char*> argv;
  argv.reserve(argv_strings.size() + 1);
  for (const auto& s : argv_strings) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + exe.string() + ": " + std::strerror(rc));
  return pid;
}

std::string exitText(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "unknown exit status";
}

/// The last non-empty line of a run's log, for the failure note.
std::string lastLogLine(const std::filesystem::path& log_path) {
  std::ifstream in(log_path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  if (last.size() > 160) last = last.substr(0, 157) + "...";
  return last;
}

const YAML::Node requireField(const YAML::Node& n, const char* key, const std::filesystem::path& file) {
  const YAML::Node v = n[key];
  if (!v) throw std::runtime_error(file.string() + ": missing field '" + key + "'");
  return v;
}

double numberOr(const YAML::Node& n, double fallback) {
  if (!n || n.IsNull()) return fallback;
  return n.as<double>();
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Aggregates of one cell, shared by the markdown and JSON tables.
struct CellFigures {
  std::map<std::string, long> outcomes;
  long crashed = 0;
  std::vector<unsigned long> failed_seeds;  ///< completed without success, or crashed
  double mean_flight_time_s = 0.0;          ///< successful runs
  double median_goal_distance_m = 0.0;
  double mean_rmse_m = 0.0;
  double mean_final_error_m = 0.0;
  double feasible_ratio = 0.0;
  long long planning_misses = 0, control_misses = 0;
  double mean_wall_s = 0.0;
  double speedup = 0.0;  ///< simulated flight time / wall time, summed over completed runs
};

CellFigures figuresOf(const CampaignCellResult& c) {
  CellFigures f;
  std::vector<double> flight, goal, rmse, final_err, wall;
  long long solves = 0, feasible = 0;
  double sim_s = 0.0, wall_s = 0.0;
  for (const auto& r : c.runs) {
    if (!r.completed) {
      ++f.crashed;
      f.failed_seeds.push_back(r.seed);
      continue;
    }
    ++f.outcomes[r.outcome];
    if (r.success) {
      flight.push_back(r.flight_time_s);
    } else {
      f.failed_seeds.push_back(r.seed);
    }
    goal.push_back(r.goal_distance_m);
    rmse.push_back(r.position_rmse_m);
    final_err.push_back(r.final_position_error_m);
    wall.push_back(r.wall_s);
    solves += r.solves;
    feasible += r.feasible;
    f.planning_misses += r.planning_misses;
    f.control_misses += r.control_misses;
    sim_s += r.flight_time_s;
    wall_s += r.wall_s;
  }
  f.mean_flight_time_s = mean(flight);
  f.median_goal_distance_m = median(goal);
  f.mean_rmse_m = mean(rmse);
  f.mean_final_error_m = mean(final_err);
  f.feasible_ratio = solves ? static_cast<double>(feasible) / static_cast<double>(solves) : 0.0;
  f.mean_wall_s = mean(wall);
  f.speedup = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  return f;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string ratio(const CampaignCellResult& c) {
  return std::to_string(c.successes()) + "/" + std::to_string(c.runs.size());
}

/// Index of the cell whose settings are `want` (all keys), or npos.
std::size_t findCell(const std::vector<CampaignCellResult>& cells, const CampaignCell& want) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].cell == want) return i;
  }
  return std::string::npos;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

long CampaignCellResult::successes() const {
  return static_cast<long>(std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.completed && r.success; }));
}

long CampaignCellResult::completed() const {
  return static_cast<long>(std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.completed; }));
}

std::vector<CampaignCell> campaignCells(const CampaignArgs& args) {
  std::vector<CampaignCell> cells = {CampaignCell{}};
  for (const auto& [key, values] : args.varies) {
    std::vector<CampaignCell> next;
    for (const auto& c : cells) {
      for (const auto& v : values) {
        CampaignCell grown = c;
        grown.emplace_back(key, v);
        next.push_back(std::move(grown));
      }
    }
    cells = std::move(next);
  }
  return cells;
}

std::string cellFolderName(const CampaignCell& cell) {
  if (cell.empty()) return "runs";
  std::string s;
  for (const auto& [k, v] : cell) {
    if (!s.empty()) s += "__";
    s += k + "-" + v;
  }
  for (char& ch : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_';
    if (!ok) ch = '_';
  }
  return s;
}

CampaignRunResult readRunSummary(const std::filesystem::path& summary_json) {
  if (!std::filesystem::exists(summary_json)) throw std::runtime_error(summary_json.string() + ": not written");
  YAML::Node root;
  try {
    root = YAML::LoadFile(summary_json.string());  // JSON is YAML
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(summary_json.string() + ": unreadable: " + e.what());
  }
  CampaignRunResult r;
  try {
    r.seed = requireField(root, "seed", summary_json).as<unsigned long>();
    r.outcome = requireField(root, "outcome", summary_json).as<std::string>();
    r.success = requireField(root, "success", summary_json).as<bool>();
    r.goal_distance_m = numberOr(requireField(root, "goal_distance_m", summary_json), 0.0);
    r.flight_time_s = numberOr(requireField(root, "flight_time_s", summary_json), 0.0);
    r.min_clearance_m = numberOr(requireField(root, "min_clearance_m", summary_json), 0.0);
    const YAML::Node est = requireField(root, "estimation", summary_json);
    r.position_rmse_m = numberOr(est["position_rmse_m"], 0.0);
    r.final_position_error_m = numberOr(est["final_position_error_m"], 0.0);
    const YAML::Node planner = requireField(root, "planner", summary_json);
    r.solves = planner["solves"] ? planner["solves"].as<long long>() : 0;
    r.feasible = planner["feasible"] ? planner["feasible"].as<long long>() : 0;
    r.solve_p50_ms = numberOr(planner["solve_p50_ms"], 0.0);
    const YAML::Node tasks = requireField(root, "tasks", summary_json);
    if (tasks["planning"] && tasks["planning"]["deadline_misses"]) {
      r.planning_misses = tasks["planning"]["deadline_misses"].as<long long>();
    }
    if (tasks["control"] && tasks["control"]["deadline_misses"]) {
      r.control_misses = tasks["control"]["deadline_misses"].as<long long>();
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(summary_json.string() + ": bad field: " + e.what());
  }
  r.completed = true;
  return r;
}

std::string campaignTableMarkdown(const CampaignArgs& args, const std::vector<CampaignCellResult>& cells) {
  std::string md = "# Campaign: " + args.mission + "\n\n";
  md += std::to_string(args.runs) + " lockstep runs per setting, seeds " + std::to_string(args.seed) + "–" +
        std::to_string(args.seed + static_cast<unsigned long>(args.runs) - 1) + ".";
  for (const auto& s : args.sets) md += " `--set " + s + "`";
  md += "\n\nSuccesses / runs (success: within the goal tolerance, no collision).\n\n";

  const auto& vary = args.varies;
  if (vary.empty()) {
    md += "| mission | successes / runs |\n|---|---|\n| " + args.mission + " | " + ratio(cells.at(0)) + " |\n";
  } else if (vary.size() == 1) {
    md += "| " + vary[0].first + " | successes / runs |\n|---|---|\n";
    for (const auto& c : cells) md += "| " + c.cell[0].second + " | " + ratio(c) + " |\n";
  } else {
    // Rows: combinations of every key but the last; columns: the last key's values.
    const auto& [col_key, col_values] = vary.back();
    std::string row_keys;
    for (std::size_t i = 0; i + 1 < vary.size(); ++i) row_keys += (i ? ", " : "") + vary[i].first;
    md += "| " + row_keys + " \\ " + col_key + " |";
    for (const auto& v : col_values) md += " " + v + " |";
    md += "\n|---|";
    for (std::size_t i = 0; i < col_values.size(); ++i) md += "---|";
    md += "\n";
    for (std::size_t start = 0; start < cells.size(); start += col_values.size()) {
      const CampaignCell& first = cells[start].cell;
      std::string row_label;
      for (std::size_t i = 0; i + 1 < first.size(); ++i) row_label += (i ? ", " : "") + first[i].second;
      md += "| " + row_label + " |";
      for (const auto& v : col_values) {
        CampaignCell want(first.begin(), first.end() - 1);
        want.emplace_back(col_key, v);
        const std::size_t idx = findCell(cells, want);
        md += " " + (idx == std::string::npos ? std::string("–") : ratio(cells[idx])) + " |";
      }
      md += "\n";
    }
  }

  md += "\n## Per setting\n\n";
  md += "| setting | successes | reached | collided | timeout | aborted | crashed | flight time (s, successes) "
        "| goal distance p50 (m) | position RMSE (m) | final error (m) | feasible solves | planning misses "
        "| control misses | wall per run (s) | × real time | failed seeds |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cells) {
    const CellFigures f = figuresOf(c);
    auto count = [&f](const char* o) {
      const auto it = f.outcomes.find(o);
      return std::to_string(it == f.outcomes.end() ? 0 : it->second);
    };
    std::string seeds;
    for (const auto s : f.failed_seeds) seeds += (seeds.empty() ? "" : " ") + std::to_string(s);
    md += "| " + cellLabel(c.cell) + " | " + ratio(c) + " | " + count("reached") + " | " + count("collided") + " | " +
          count("timeout") + " | " + count("aborted") + " | " + std::to_string(f.crashed) + " | " +
          fmt("%.2f", f.mean_flight_time_s) + " | " + fmt("%.2f", f.median_goal_distance_m) + " | " +
          fmt("%.3f", f.mean_rmse_m) + " | " + fmt("%.3f", f.mean_final_error_m) + " | " +
          fmt("%.0f%%", 100.0 * f.feasible_ratio) + " | " + std::to_string(f.planning_misses) + " | " +
          std::to_string(f.control_misses) + " | " + fmt("%.1f", f.mean_wall_s) + " | " + fmt("%.1f", f.speedup) +
          " | " + (seeds.empty() ? "–" : seeds) + " |\n";
  }
  return md;
}

std::string campaignTableJson(const CampaignArgs& args, const std::vector<CampaignCellResult>& cells) {
  JsonWriter w;
  w.beginObject().field("mission", args.mission).field("runs_per_setting", args.runs).field("base_seed", args.seed);
  w.key("sets").beginArray();
  for (const auto& s : args.sets) w.value(s);
  w.endArray();
  w.key("vary").beginArray();
  for (const auto& [k, values] : args.varies) {
    w.beginObject().field("key", k).key("values").beginArray();
    for (const auto& v : values) w.value(v);
    w.endArray().endObject();
  }
  w.endArray();
  w.key("cells").beginArray();
  for (const auto& c : cells) {
    const CellFigures f = figuresOf(c);
    w.beginObject();
    w.key("settings").beginObject();
    for (const auto& [k, v] : c.cell) w.field(k, v);
    w.endObject();
    w.field("folder", cellFolderName(c.cell))
        .field("runs", static_cast<long>(c.runs.size()))
        .field("completed", c.completed())
        .field("successes", c.successes())
        .field("success_rate", c.runs.empty() ? 0.0 : static_cast<double>(c.successes()) / static_cast<double>(c.runs.size()));
    w.key("outcomes").beginObject();
    for (const auto& [o, n] : f.outcomes) w.field(o, n);
    w.endObject();
    w.field("crashed", f.crashed);
    w.key("failed_seeds").beginArray();
    for (const auto s : f.failed_seeds) w.value(s);
    w.endArray();
    w.field("mean_flight_time_s", f.mean_flight_time_s)
        .field("median_goal_distance_m", f.median_goal_distance_m)
        .field("mean_position_rmse_m", f.mean_rmse_m)
        .field("mean_final_position_error_m", f.mean_final_error_m)
        .field("planner_feasible_ratio", f.feasible_ratio)
        .field("planning_deadline_misses", f.planning_misses)
        .field("control_deadline_misses", f.control_misses)
        .field("mean_wall_s", f.mean_wall_s)
        .field("speedup_vs_realtime", f.speedup);
    w.key("run_results").beginArray();
    for (const auto& r : c.runs) {
      w.beginObject().field("seed", r.seed).field("completed", r.completed);
      if (!r.completed) {
        w.field("failure", r.failure);
      } else {
        w.field("outcome", r.outcome)
            .field("success", r.success)
            .field("goal_distance_m", r.goal_distance_m)
            .field("flight_time_s", r.flight_time_s)
            .field("min_clearance_m", r.min_clearance_m)
            .field("position_rmse_m", r.position_rmse_m)
            .field("final_position_error_m", r.final_position_error_m)
            .field("solves", r.solves)
            .field("feasible", r.feasible)
            .field("solve_p50_ms", r.solve_p50_ms)
            .field("planning_deadline_misses", r.planning_misses)
            .field("control_deadline_misses", r.control_misses)
            .field("wall_s", r.wall_s);
      }
      w.endObject();
    }
    w.endArray();
    w.endObject();
  }
  w.endArray().endObject();
  return w.str() + "\n";
}

int campaignCommand(const CampaignArgs& args, const std::filesystem::path& exe) {
  const std::vector<CampaignCell> cells = campaignCells(args);
  // Bad input fails here, before any run starts: every cell's mission must load.
  for (const auto& cell : cells) {
    std::vector<std::string> sets = args.sets;
    for (const auto& [k, v] : cell) sets.push_back(k + "=" + v);
    (void)loadMission(args.mission, sets, args.seed);
  }
  if (!std::filesystem::exists(exe)) throw std::runtime_error("cannot find the aerobat executable at " + exe.string());
  const std::filesystem::path out = args.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());

  std::vector<CampaignCellResult> results(cells.size());
  std::vector<Job> jobs;
  // Seed-major order: a partial campaign (Ctrl-C) has every setting at similar run counts.
  for (std::size_t r = 0; r < static_cast<std::size_t>(args.runs); ++r) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const unsigned long seed = args.seed + static_cast<unsigned long>(r);
      jobs.push_back({c, r, seed, out / cellFolderName(cells[c]) / ("seed_" + std::to_string(seed))});
    }
  }
  for (std::size_t c = 0; c < cells.size(); ++c) {
    results[c].cell = cells[c];
    results[c].runs.resize(static_cast<std::size_t>(args.runs));
  }
  std::printf("campaign: %zu setting(s) x %ld run(s) = %zu lockstep runs, %ld at a time, outputs in %s\n", cells.size(),
              args.runs, jobs.size(), args.jobs, out.string().c_str());
  std::fflush(stdout);

  CampaignSignalGuard guard;
  std::map<pid_t, Running> running;
  std::size_t next = 0, finished = 0, crashed = 0;
  const Clock::time_point t0 = Clock::now();
  bool forwarded = false;
  while (next < jobs.size() || !running.empty()) {
    const bool stopping = g_campaign_interrupted.load();
    while (!stopping && next < jobs.size() && static_cast<long>(running.size()) < args.jobs) {
      const Job& job = jobs[next++];
      std::filesystem::create_directories(job.dir, ec);
      if (ec) throw std::runtime_error("cannot create " + job.dir.string() + ": " + ec.message());
      const pid_t pid = spawnRun(exe, runArguments(args, cells[job.cell], job), job.dir / "run.log");
      running[pid] = {job, Clock::now()};
    }
    if (stopping && !forwarded) {
      // Runs in our process group got a terminal's SIGINT themselves; a signal sent to the
      // campaign alone is passed on so that every run stops and writes its outputs.
      for (const auto& [pid, r] : running) kill(pid, SIGTERM);
      forwarded = true;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running done = it->second;
    running.erase(it);
    const double wall_s = std::chrono::duration<double>(Clock::now() - done.started).count();
    CampaignRunResult r;
    const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (exited_ok) {
      try {
        r = readRunSummary(done.job.dir / "summary.json");
      } catch (const std::exception& e) {
        r.failure = e.what();
      }
    } else {
      r.failure = exitText(status);
      const std::string last = lastLogLine(done.job.dir / "run.log");
      if (!last.empty()) r.failure += ": " + last;
    }
    r.seed = done.job.seed;
    r.wall_s = wall_s;
    if (!r.completed) ++crashed;
    CampaignCellResult& cell = results[done.job.cell];
    cell.runs[done.job.run] = r;
    ++finished;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double eta = finished ? elapsed / static_cast<double>(finished) * static_cast<double>(jobs.size() - finished) : 0.0;
    if (r.completed) {
      std::printf("[%4zu/%zu] %s seed %lu: %s, %.2f s flown, goal %.2f m (wall %.1f s; cell %ld/%ld; eta %.0f s)\n",
                  finished, jobs.size(), cellLabel(cell.cell).c_str(), r.seed, r.outcome.c_str(), r.flight_time_s,
                  r.goal_distance_m, wall_s, cell.successes(), cell.completed(), eta);
    } else {
      std::printf("[%4zu/%zu] %s seed %lu: FAILED (%s); log in %s\n", finished, jobs.size(), cellLabel(cell.cell).c_str(),
                  r.seed, r.failure.c_str(), (done.job.dir / "run.log").string().c_str());
    }
    std::fflush(stdout);
  }

  // Runs never started (interrupted campaign) are dropped from the table; jobs are
  // seed-major, so within each cell those are the trailing ones.
  const bool interrupted = g_campaign_interrupted.load();
  for (std::size_t i = jobs.size(); i-- > next;) {
    auto& runs = results[jobs[i].cell].runs;
    runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(jobs[i].run));
  }
  const std::string md = campaignTableMarkdown(args, results);
  writeText(out / "table.md", md);
  writeText(out / "table.json", campaignTableJson(args, results));
  std::printf("\n%s\ntables in %s and %s\n", md.c_str(), (out / "table.md").string().c_str(),
              (out / "table.json").string().c_str());
  if (interrupted) std::printf("campaign interrupted: %zu of %zu runs finished\n", finished, jobs.size());
  if (crashed) std::printf("%zu run(s) did not complete (see their run.log)\n", crashed);
  return interrupted || crashed ? 1 : 0;
}

}  // namespace aerobat::apps
