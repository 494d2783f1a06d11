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
#include <memory>
#include <stdexcept>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/campaign_backend.hpp"
#include "aerobat/apps/campaign_paths_svg.hpp"
#include "aerobat/apps/campaign_slurm.hpp"
#include "aerobat/apps/failure_triage.hpp"
#include "aerobat/apps/json_text.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_outputs.hpp"
#include "aerobat/apps/svg_map.hpp"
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

struct Running {
  std::size_t job = 0;
  Clock::time_point started;
};

/// Start one `aerobat run` child with stdout and stderr in DIR/run.log. Throws on failure.
pid_t spawnRun(const std::filesystem::path& exe, const std::vector<std::string>& argv_strings,
               const std::filesystem::path& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW,
                                   0644);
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

const Json& requireField(const Json& n, const char* key, const std::filesystem::path& file) {
  if (!n.is_object() || !n.contains(key)) throw std::runtime_error(file.string() + ": missing field '" + key + "'");
  return n.at(key);
}

/// The number at `key` of object `n` (null, as non-finite numbers are written, or missing: fallback).
double numberOr(const Json& n, const char* key, double fallback) {
  if (!n.is_object()) return fallback;
  const auto it = n.find(key);
  if (it == n.end() || it->is_null()) return fallback;
  return it->get<double>();
}

/// The count at `key` of object `n` (missing: 0); an integer, never negative.
long long countOr0(const Json& n, const char* key) {
  if (!n.is_object() || !n.contains(key)) return 0;
  const Json& v = n.at(key);
  if (!v.is_number_integer() || v.get<long long>() < 0) {
    throw std::runtime_error(std::string("'") + key + "' is not a count: " + v.dump());
  }
  return v.get<long long>();
}

/// Two settings whose folder names are equal would overwrite each other's runs.
void checkDistinctFolders(const std::vector<CampaignCell>& cells) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto [it, fresh] = seen.emplace(cellFolderName(cells[i]), i);
    if (fresh) continue;
    const std::string a = campaignCellLabel(cells[it->second]), b = campaignCellLabel(cells[i]);
    if (a == b) throw core::ConfigError("campaign: the setting '" + a + "' is listed twice in --vary");
    throw core::ConfigError("campaign: settings '" + a + "' and '" + b + "' would share the folder '" + it->first +
                            "' (folder names keep letters, digits, '.', '-' and '_' and turn the rest into '_'; "
                            "choose values that differ in those)");
  }
}

/// An error about a `--vary` value, which loadMission reports as an override (`--set K...`),
/// said as `--vary K...`.
std::string asVaryError(const std::string& message, const CampaignCell& cell) {
  const std::string set = "--set ";
  if (message.rfind(set, 0) != 0) return message;
  const std::string key = message.substr(set.size(), message.find(':') - set.size());
  for (const auto& [k, v] : cell) {
    if (key == k || key.rfind(k + ".", 0) == 0) return "--vary " + message.substr(set.size());
  }
  return message;
}

/// Bad input fails here, before any run starts: folder names must differ and every cell's
/// mission must load.
void validateCampaign(const CampaignArgs& args, const std::vector<CampaignCell>& cells) {
  checkDistinctFolders(cells);
  for (const auto& cell : cells) {
    std::vector<std::string> sets = args.sets;
    for (const auto& [k, v] : cell) sets.push_back(k + "=" + v);
    try {
      (void)loadMission(args.mission, sets, args.seed);
    } catch (const core::ConfigError& e) {
      throw core::ConfigError(asVaryError(e.what(), cell));
    }
  }
}

/// DIR/<setting>.paths.svg for every setting: its runs' flown paths over the world of the
/// setting's mission. A setting whose mission no longer loads is skipped with a message (the
/// runs and tables are written already).
void writeCampaignPictures(const CampaignArgs& args, const std::vector<CampaignCellResult>& results,
                           const std::filesystem::path& out) {
  for (const auto& c : results) {
    std::vector<std::string> sets = args.sets;
    for (const auto& [k, v] : c.cell) sets.push_back(k + "=" + v);
    const std::string folder = cellFolderName(c.cell);
    try {
      const Mission m = loadMission(args.mission, sets, args.seed);
      CampaignPathsPicture pic;
      pic.title = "aerobat campaign — " + args.mission + (c.cell.empty() ? "" : " — " + campaignCellLabel(c.cell));
      pic.notes.push_back("flown paths (truth, top-down) of every run, seeds " + std::to_string(args.seed) + "–" +
                          std::to_string(args.seed + static_cast<unsigned long>(std::max(args.runs, 1L)) - 1));
      pic.walls = wallGrid(*m.world);
      pic.start = m.start.position_W.head<2>();
      pic.goal = m.goal.position_W.head<2>();
      pic.goal_tolerance_m = m.goal.tolerance_m;
      for (const auto& r : c.runs) {
        const auto dir = out / folder / ("seed_" + std::to_string(r.seed));
        pic.runs.push_back(readCampaignRunPath(dir, r.seed, r.completed ? r.outcome : std::string()));
      }
      writeFileAtomically(out / (folder + ".paths.svg"), renderCampaignPathsSvg(pic));
    } catch (const std::exception& e) {
      std::printf("campaign: no %s.paths.svg: %s\n", folder.c_str(), e.what());
    }
  }
}

/// A run directory must be a real directory: one planted as a link would take the run's
/// outputs elsewhere.
void makeRunDir(const std::filesystem::path& out, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  for (auto p = dir; p != out && p.has_relative_path(); p = p.parent_path()) {
    if (std::filesystem::is_symlink(p, ec)) {
      throw std::runtime_error(p.string() + " is a symbolic link; a campaign writes only into folders it made");
    }
  }
}

/// What the run `job` left, given its wait status; `interrupted`: the campaign is stopping.
CampaignRunResult collectRun(const CampaignJob& job, int status, bool interrupted) {
  const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  CampaignRunResult r = collectRunFolder(job.dir, exited_ok, exited_ok ? "" : exitText(status));
  if (!exited_ok) {
    // Stopped with the campaign: by the signal itself, or exiting 128 + its number.
    r.aborted = interrupted && (WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) > 128));
  }
  r.seed = job.seed;
  return r;
}

/// `--backend local`: the runs as child processes of this one, at most --jobs at a time, in
/// job order.
class LocalPool final : public CampaignBackend {
 public:
  LocalPool(const CampaignArgs& args, const std::vector<CampaignCell>& cells, std::filesystem::path exe)
      : args_(args), cells_(cells), exe_(std::move(exe)) {}

  [[nodiscard]] std::string where() const override { return std::to_string(args_.jobs) + " at a time"; }

  void run(const std::vector<CampaignJob>& jobs, const CampaignRunDone& done) override {
    const std::filesystem::path out = args_.out_dir;
    std::map<pid_t, Running> running;
    std::size_t next = 0;
    bool forwarded = false;
    while (next < jobs.size() || !running.empty()) {
      const bool stopping = g_campaign_interrupted.load();
      while (!stopping && next < jobs.size() && static_cast<long>(running.size()) < args_.jobs) {
        const CampaignJob& job = jobs[next];
        makeRunDir(out, job.dir);
        const pid_t pid = spawnRun(exe_, campaignRunArguments(args_, cells_[job.cell], job), job.dir / "run.log");
        running[pid] = {next++, Clock::now()};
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
      const Running ended = it->second;
      running.erase(it);
      const double wall_s = std::chrono::duration<double>(Clock::now() - ended.started).count();
      CampaignRunResult r = collectRun(jobs[ended.job], status, g_campaign_interrupted.load());
      r.wall_s = wall_s;
      done(ended.job, r);
    }
  }

 private:
  const CampaignArgs& args_;
  const std::vector<CampaignCell>& cells_;
  std::filesystem::path exe_;
};

}  // namespace

bool campaignInterrupted() { return g_campaign_interrupted.load(); }

void triageInto(CampaignRunResult& r, const std::filesystem::path& run_dir) {
  if (!r.completed) {
    r.failure_class = "crashed";
    r.failure_detail = r.failure;
    return;
  }
  try {
    const Triage t = triageRun(run_dir);
    r.failure_class = failureClassName(t.failure);
    r.failure_detail = t.detail;
  } catch (const std::exception& e) {
    r.failure_class = "unknown";
    r.failure_detail = e.what();
  }
}

void validateCampaignSettings(const CampaignArgs& args, const std::vector<CampaignCell>& cells) {
  validateCampaign(args, cells);
}

void makeCampaignRunDir(const std::filesystem::path& out, const std::filesystem::path& dir) { makeRunDir(out, dir); }

std::vector<std::string> campaignRunArguments(const CampaignArgs& args, const CampaignCell& cell, const CampaignJob& job) {
  std::vector<std::string> a = {"aerobat", "run", args.mission, "--clock", "lockstep", "--seed",
                                std::to_string(job.seed), "--out", job.dir.string(), "--quiet", "--no-dds"};
  if (args.exec_time_measured) {
    a.push_back("--exec-time");
    a.push_back("measured");
  }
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

CampaignRunResult collectRunFolder(const std::filesystem::path& dir, bool exited_ok, const std::string& failure) {
  CampaignRunResult r;
  if (exited_ok) {
    try {
      r = readRunSummary(dir / "summary.json");
    } catch (const std::exception& e) {
      r.failure = e.what();
    }
  } else {
    r.failure = failure;
    const std::string last = lastLogLine(dir / "run.log");
    if (!last.empty()) r.failure += ": " + last;
  }
  return r;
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
  return folderSafe(std::move(s));
}

std::string folderSafe(std::string name) {
  for (char& ch : name) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_';
    if (!ok) ch = '_';
  }
  return name;
}

CampaignRunResult readRunSummary(const std::filesystem::path& summary_json) {
  if (!std::filesystem::exists(summary_json)) throw std::runtime_error(summary_json.string() + ": not written");
  Json root;
  try {
    std::ifstream in(summary_json);
    root = Json::parse(in);
  } catch (const Json::exception& e) {
    throw std::runtime_error(summary_json.string() + ": unreadable: " + e.what());
  }
  CampaignRunResult r;
  try {
    const Json& seed = requireField(root, "seed", summary_json);
    if (!seed.is_number_unsigned()) throw std::runtime_error("'seed' is not a seed: " + seed.dump());
    r.seed = seed.get<unsigned long>();
    r.outcome = requireField(root, "outcome", summary_json).get<std::string>();
    r.success = requireField(root, "success", summary_json).get<bool>();
    (void)requireField(root, "goal_distance_m", summary_json);
    (void)requireField(root, "flight_time_s", summary_json);
    (void)requireField(root, "min_clearance_m", summary_json);
    r.goal_distance_m = numberOr(root, "goal_distance_m", 0.0);
    r.flight_time_s = numberOr(root, "flight_time_s", 0.0);
    r.min_clearance_m = numberOr(root, "min_clearance_m", 0.0);
    const Json& est = requireField(root, "estimation", summary_json);
    r.position_rmse_m = numberOr(est, "position_rmse_m", 0.0);
    r.final_position_error_m = numberOr(est, "final_position_error_m", 0.0);
    if (root.contains("perception")) {
      const Json& perception = root.at("perception");
      r.visibility_mean = numberOr(perception, "visibility_mean", 0.0);
      r.features_tracked_mean = numberOr(perception, "features_tracked_mean", 0.0);
    }
    const Json& planner = requireField(root, "planner", summary_json);
    r.solves = countOr0(planner, "solves");
    r.feasible = countOr0(planner, "feasible");
    r.solve_p50_ms = numberOr(planner, "solve_p50_ms", 0.0);
    const Json& tasks = requireField(root, "tasks", summary_json);
    if (tasks.contains("planning")) r.planning_misses = countOr0(tasks.at("planning"), "deadline_misses");
    if (tasks.contains("control")) r.control_misses = countOr0(tasks.at("control"), "deadline_misses");
  } catch (const Json::exception& e) {
    throw std::runtime_error(summary_json.string() + ": bad field: " + e.what());
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind(summary_json.string() + ": ", 0) == 0) throw;
    throw std::runtime_error(summary_json.string() + ": bad field: " + what);
  }
  r.completed = true;
  r.aborted = r.outcome == "aborted";
  return r;
}

int campaignCommand(const CampaignArgs& given, const std::filesystem::path& exe) {
  if (given.missions.size() > 1) return campaignOfMissions(given, exe);
  return campaignOfOneMission(given, exe, nullptr);
}

int campaignOfOneMission(const CampaignArgs& given, const std::filesystem::path& exe,
                         std::vector<CampaignCellResult>* results_out) {
  // A resumed campaign is the one recorded when it was submitted (and validated then).
  const bool resuming = !given.resume_dir.empty();
  const CampaignArgs args = resuming ? recordedSlurmCampaign(given) : given;
  const std::vector<CampaignCell> cells = campaignCells(args);
  if (!resuming) validateCampaign(args, cells);
  if (!std::filesystem::exists(exe)) throw std::runtime_error("cannot find the aerobat executable at " + exe.string());
  const std::filesystem::path out = args.out_dir;
  prepareOutputDir(out);

  std::vector<CampaignCellResult> results(cells.size());
  std::vector<CampaignJob> jobs;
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
  std::unique_ptr<CampaignBackend> backend;
  if (args.backend == CampaignArgs::Backend::kSlurm) {
    backend = makeSlurmBackend(args, cells, exe);
  } else {
    backend = std::make_unique<LocalPool>(args, cells, exe);
  }
  std::printf("campaign: %zu setting(s) x %ld run(s) = %zu lockstep runs, %s, outputs in %s\n", cells.size(),
              args.runs, jobs.size(), backend->where().c_str(), out.string().c_str());
  std::fflush(stdout);

  CampaignSignalGuard guard;
  std::vector<bool> reported(jobs.size(), false);
  std::size_t finished = 0, crashed = 0, aborted = 0;
  const Clock::time_point t0 = Clock::now();
  backend->run(jobs, [&](std::size_t i, const CampaignRunResult& r) {
    const CampaignJob& job = jobs[i];
    reported[i] = true;
    if (!r.completed && !r.aborted) ++crashed;
    if (r.aborted) ++aborted;
    CampaignCellResult& cell = results[job.cell];
    cell.runs[job.run] = r;
    if (!r.aborted && !(r.completed && r.success)) triageInto(cell.runs[job.run], job.dir);
    ++finished;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double eta = finished ? elapsed / static_cast<double>(finished) * static_cast<double>(jobs.size() - finished) : 0.0;
    if (r.completed) {
      std::printf("[%4zu/%zu] %s seed %lu: %s, %.2f s flown, goal %.2f m (wall %.1f s; cell %ld/%ld; eta %.0f s)\n",
                  finished, jobs.size(), campaignCellLabel(cell.cell).c_str(), r.seed, r.outcome.c_str(), r.flight_time_s,
                  r.goal_distance_m, r.wall_s, cell.successes(), cell.completed(), eta);
    } else {
      std::printf("[%4zu/%zu] %s seed %lu: FAILED (%s); log in %s\n", finished, jobs.size(), campaignCellLabel(cell.cell).c_str(),
                  r.seed, r.failure.c_str(), (job.dir / "run.log").string().c_str());
    }
    std::fflush(stdout);
  });

  // Runs never started (interrupted campaign) are dropped from the table; jobs are
  // seed-major, so erasing from the last job back keeps every later index of a cell valid.
  const bool interrupted = g_campaign_interrupted.load();
  for (std::size_t i = jobs.size(); i-- > 0;) {
    if (reported[i]) continue;
    auto& runs = results[jobs[i].cell].runs;
    runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(jobs[i].run));
  }
  const std::string md = campaignTableMarkdown(args, results);
  writeFileAtomically(out / "table.md", md);
  writeFileAtomically(out / "table.json", campaignTableJson(args, results));
  writeCampaignPictures(args, results, out);
  std::printf("\n%s\ntables in %s and %s\n", md.c_str(), (out / "table.md").string().c_str(),
              (out / "table.json").string().c_str());
  if (interrupted) std::printf("campaign interrupted: %zu of %zu runs finished\n", finished, jobs.size());
  if (crashed) std::printf("%zu run(s) did not complete (see their run.log)\n", crashed);
  if (results_out) *results_out = std::move(results);
  // Locally a run is aborted only when the campaign is interrupted; on Slurm it may also be
  // cancelled from outside (scancel): the campaign is not complete either way.
  return interrupted || crashed || aborted ? 1 : 0;
}

}  // namespace aerobat::apps
