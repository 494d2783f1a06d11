// `aerobat campaign --backend slurm`: submission, waiting, cancelling and resuming
// (campaign_slurm.hpp).
#include "aerobat/apps/campaign_slurm.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/slurm_client.hpp"
#include "aerobat/core/config.hpp"

namespace aerobat::apps {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

/// One submitted array: task t flies job jobs[t], line offset + t + 1 of `list`.
struct SlurmArray {
  std::string job_id;
  std::string list;  ///< file name in DIR/slurm
  std::size_t offset = 0;
  std::vector<std::size_t> jobs;
};

/// DIR/slurm/campaign.json.
struct SlurmRecord {
  CampaignArgs args;  ///< as given (the tables show them so)
  std::string cwd;    ///< where it was submitted from (relative paths of `args` are relative to it)
  std::string exe;
  std::vector<SlurmArray> arrays;
};

constexpr int kRecordFormat = 1;
/// How long a task Slurm calls ended may lack its end record (a shared filesystem shows files
/// written on a node late) before it is judged without one.
constexpr double kRecordGraceS = 30.0;
/// How long a cancelled campaign waits, beyond KillWait, for its runs to write their outputs.
constexpr double kCancelGraceS = 30.0;
constexpr double kMinPollS = 2.0, kMaxPollS = 10.0;

std::string recordText(const SlurmRecord& rec) {
  const CampaignArgs& a = rec.args;
  json vary = json::array();
  for (const auto& [k, values] : a.varies) vary.push_back({{"key", k}, {"values", values}});
  json arrays = json::array();
  for (const auto& arr : rec.arrays) {
    arrays.push_back({{"job_id", arr.job_id}, {"list", arr.list}, {"offset", arr.offset}, {"jobs", arr.jobs}});
  }
  const json j = {{"format", kRecordFormat},  {"mission", a.mission},
                  {"runs", a.runs},           {"seed", a.seed},
                  {"sets", a.sets},           {"vary", vary},
                  {"out", a.out_dir},         {"cwd", rec.cwd},
                  {"exe", rec.exe},           {"slurm_partition", a.slurm_partition},
                  {"slurm_time", a.slurm_time}, {"slurm_args", a.slurm_args},
                  {"jobs", a.jobs_given ? a.jobs : 0}, {"arrays", arrays},
                  {"exec_time", a.exec_time_measured ? "measured" : "injected"}};
  return j.dump(1) + "\n";
}

SlurmRecord loadRecord(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "slurm" / "campaign.json";
  std::ifstream in(file);
  if (!in) {
    throw core::ConfigError("--resume " + dir.string() + ": no Slurm campaign there (" + file.string() +
                            " is missing)");
  }
  SlurmRecord rec;
  try {
    const json j = json::parse(in);
    if (j.at("format").get<int>() != kRecordFormat) throw std::runtime_error("unknown format");
    CampaignArgs& a = rec.args;
    a.backend = CampaignArgs::Backend::kSlurm;
    a.mission = j.at("mission").get<std::string>();
    a.runs = j.at("runs").get<long>();
    a.seed = j.at("seed").get<unsigned long>();
    a.sets = j.at("sets").get<std::vector<std::string>>();
    for (const auto& v : j.at("vary")) {
      a.varies.emplace_back(v.at("key").get<std::string>(), v.at("values").get<std::vector<std::string>>());
    }
    a.out_dir = j.at("out").get<std::string>();
    a.slurm_partition = j.at("slurm_partition").get<std::string>();
    a.slurm_time = j.at("slurm_time").get<std::string>();
    a.slurm_args = j.at("slurm_args").get<std::vector<std::string>>();
    a.jobs = j.at("jobs").get<long>();
    a.exec_time_measured = j.value("exec_time", std::string("injected")) == "measured";
    a.jobs_given = a.jobs > 0;
    if (!a.jobs_given) a.jobs = 1;
    rec.cwd = j.at("cwd").get<std::string>();
    rec.exe = j.at("exe").get<std::string>();
    for (const auto& arr : j.at("arrays")) {
      rec.arrays.push_back({arr.at("job_id").get<std::string>(), arr.at("list").get<std::string>(),
                            arr.at("offset").get<std::size_t>(), arr.at("jobs").get<std::vector<std::size_t>>()});
    }
  } catch (const std::exception& e) {
    throw core::ConfigError("--resume " + dir.string() + ": " + file.string() + " is unreadable (" + e.what() + ")");
  }
  return rec;
}

std::string joinIds(const std::vector<std::string>& ids) {
  std::string s;
  for (const auto& id : ids) s += (s.empty() ? "" : ", ") + id;
  return s;
}

/// The outcomes a run's summary gives when its flight ended on its own.
bool hasFlightResult(const std::filesystem::path& dir) {
  try {
    const CampaignRunResult r = readRunSummary(dir / "summary.json");
    return !r.aborted && r.outcome != "incomplete";
  } catch (const std::exception&) {
    return false;
  }
}

class SlurmBackend final : public CampaignBackend {
 public:
  SlurmBackend(const CampaignArgs& args, const std::vector<CampaignCell>& cells, const std::filesystem::path& exe)
      : args_(args), cells_(cells), resuming_(!args.resume_dir.empty()) {
    out_ = std::filesystem::absolute(args.out_dir).lexically_normal();
    if (out_.filename().empty()) out_ = out_.parent_path();  // "DIR/"
    slurm_dir_ = out_ / "slurm";
    if (resuming_) {
      record_ = loadRecord(out_);
    } else {
      record_.cwd = std::filesystem::current_path().string();
      record_.exe = std::filesystem::absolute(exe).lexically_normal().string();
    }
    // The runs' arguments as given, and the slurm options given now (a resume may change them
    // for the runs it submits again).
    record_.args = args;
    record_.args.out_dir = out_.string();
    config_ = client_.config();
    if (config_.max_array_size < 1) {
      throw std::runtime_error("campaign --backend slurm: this cluster allows no job arrays (MaxArraySize = 0)");
    }
  }

  [[nodiscard]] std::string where() const override {
    std::string w = "as Slurm job arrays of at most " + std::to_string(config_.max_array_size) + " tasks";
    if (args_.jobs_given) w += ", " + std::to_string(args_.jobs) + " running at a time";
    return resuming_ ? w + ", resumed" : w;
  }

  void run(const std::vector<CampaignJob>& jobs, const CampaignRunDone& done) override {
    jobs_ = &jobs;
    std::vector<std::size_t> to_submit;
    if (!resuming_) {
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        makeCampaignRunDir(args_.out_dir, jobs[i].dir);
        to_submit.push_back(i);
      }
      // Task logs an earlier campaign left in this folder (job ids repeat when a cluster is
      // set up anew) must not pass for this campaign's.
      std::error_code ec;
      std::filesystem::remove_all(slurm_dir_ / "logs", ec);
    } else if (args_.rerun_missing) {
      to_submit = missingRuns();
      std::printf("campaign: %zu run(s) without a result to submit again\n", to_submit.size());
    }
    std::filesystem::create_directories(slurm_dir_ / "logs");
    writeFileAtomically(slurm_dir_ / "run_task.sh", slurmTaskScript());
    std::filesystem::permissions(slurm_dir_ / "run_task.sh",
                                 std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec |
                                     std::filesystem::perms::others_exec,
                                 std::filesystem::perm_options::add);
    if (!to_submit.empty()) submit(to_submit);
    if (record_.arrays.empty()) throw std::runtime_error("campaign: " + slurm_dir_.string() + ": no job array was submitted");
    std::printf("campaign: Slurm job array(s) %s; if this process stops, `aerobat campaign --resume %s` collects them\n",
                joinIds(arrayIds()).c_str(), out_.string().c_str());
    std::fflush(stdout);
    wait(done);
  }

 private:
  std::vector<std::string> arrayIds() const {
    std::vector<std::string> ids;
    for (const auto& a : record_.arrays) ids.push_back(a.job_id);
    return ids;
  }

  /// Task key (`A_i`) and log of each job's latest submission.
  struct Task {
    std::string key;
    std::filesystem::path log;
  };
  std::vector<std::optional<Task>> latestTasks() const {
    std::vector<std::optional<Task>> tasks(jobs_->size());
    for (const auto& a : record_.arrays) {
      for (std::size_t t = 0; t < a.jobs.size(); ++t) {
        const std::string key = a.job_id + "_" + std::to_string(t);
        if (a.jobs[t] < tasks.size()) tasks[a.jobs[t]] = Task{key, slurm_dir_ / "logs" / (key + ".out")};
      }
    }
    return tasks;
  }

  /// The runs --rerun-missing submits: neither queued nor running, and without a flight result.
  std::vector<std::size_t> missingRuns() const {
    const auto states = client_.queue(arrayIds());
    if (!states) throw std::runtime_error("campaign --rerun-missing: squeue did not answer; try again");
    const auto tasks = latestTasks();
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < jobs_->size(); ++i) {
      if (tasks[i]) {
        const auto it = states->find(tasks[i]->key);
        if (it != states->end() && !isFinalSlurmState(it->second)) continue;
      }
      if (!hasFlightResult((*jobs_)[i].dir)) missing.push_back(i);
    }
    return missing;
  }

  /// Write the run list of `which` and submit it as arrays of at most MaxArraySize tasks.
  void submit(const std::vector<std::size_t>& which) {
    std::set<std::string> lists;
    for (const auto& a : record_.arrays) lists.insert(a.list);
    const std::string list = resuming_ ? "rerun_" + std::to_string(lists.size()) + ".txt" : "runs.txt";
    const std::filesystem::path cwd = record_.cwd;
    const CampaignArgs run_args = absoluteCampaignPaths(args_, cwd);
    std::string text;
    for (const std::size_t i : which) {
      const CampaignJob& job = (*jobs_)[i];
      CampaignJob abs_job = job;
      abs_job.dir = (cwd / job.dir).lexically_normal();
      std::vector<std::string> command = campaignRunArguments(run_args, absoluteCellPaths(cells_[job.cell], cwd), abs_job);
      command[0] = record_.exe;
      text += slurmRunListLine(abs_job.dir, command) + "\n";
    }
    writeFileAtomically(slurm_dir_ / list, text);
    const auto chunk = static_cast<std::size_t>(config_.max_array_size);
    for (std::size_t offset = 0; offset < which.size(); offset += chunk) {
      SlurmArray a;
      a.list = list;
      a.offset = offset;
      a.jobs.assign(which.begin() + static_cast<std::ptrdiff_t>(offset),
                    which.begin() + static_cast<std::ptrdiff_t>(std::min(which.size(), offset + chunk)));
      SlurmArraySubmit s;
      s.job_name = "aerobat-" + out_.filename().string();
      s.tasks = a.jobs.size();
      s.max_running = args_.jobs_given ? args_.jobs : 0;
      s.output_pattern = (slurm_dir_ / "logs" / "%A_%a.out").string();
      s.chdir = out_.string();
      s.partition = args_.slurm_partition;
      s.time_limit = args_.slurm_time;
      s.extra = args_.slurm_args;
      s.script_and_args = {(slurm_dir_ / "run_task.sh").string(), (slurm_dir_ / list).string(), std::to_string(offset)};
      try {
        a.job_id = client_.submit(s);
      } catch (const std::exception& e) {
        // Arrays already submitted stay recorded (and running): --resume collects them.
        writeFileAtomically(slurm_dir_ / "campaign.json", recordText(record_));
        if (record_.arrays.empty()) throw;
        throw std::runtime_error(std::string(e.what()) + "; the job array(s) " + joinIds(arrayIds()) +
                                 " submitted before keep running: `aerobat campaign --resume " + out_.string() +
                                 " --rerun-missing` collects them and submits the rest");
      }
      record_.arrays.push_back(a);
      writeFileAtomically(slurm_dir_ / "campaign.json", recordText(record_));
    }
  }

  /// Runs reported so far by how they ended, and those never started.
  struct Tally {
    std::size_t done = 0, failed = 0, aborted = 0, never = 0;
  };

  /// Poll until every run has ended, reporting each; cancels the arrays when interrupted.
  void wait(const CampaignRunDone& done) {
    const auto tasks = latestTasks();
    std::set<std::size_t> outstanding;
    for (std::size_t i = 0; i < jobs_->size(); ++i) {
      if (tasks[i]) outstanding.insert(i);
    }
    Tally tally;
    std::string last_status;
    bool cancelled = false, warned = false;
    Clock::time_point give_up{};
    // squeue every 2 s while runs end, backing off to every 10 s while nothing changes.
    double interval_s = kMinPollS;
    while (!outstanding.empty()) {
      if (campaignInterrupted() && !cancelled) {
        std::string why;
        std::printf("campaign: interrupted: cancelling Slurm job array(s) %s\n", joinIds(arrayIds()).c_str());
        if (!client_.cancel(arrayIds(), why)) std::printf("campaign: scancel failed: %s\n", why.c_str());
        std::fflush(stdout);
        cancelled = true;
        give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                     static_cast<double>(config_.kill_wait_s) + kCancelGraceS));
      }
      // Past the grace a cancelled campaign stops waiting, even for a controller that does not answer.
      const bool past_grace = cancelled && Clock::now() > give_up;
      auto states = queueStates(tasks, outstanding);
      if (!states && !past_grace) {
        if (!warned) std::printf("campaign: squeue did not answer; trying again\n");
        warned = true;
        sleepFor(interval_s);
        continue;
      }
      std::size_t pending = 0, running = 0;
      for (auto it = outstanding.begin(); it != outstanding.end();) {
        const SlurmTaskJudgement j = judge(*it, *tasks[*it], states ? *states : SlurmTaskStates{}, cancelled, past_grace);
        if (j.verdict == SlurmTaskVerdict::kPending || j.verdict == SlurmTaskVerdict::kRunning) {
          ++(j.verdict == SlurmTaskVerdict::kPending ? pending : running);
          ++it;
          continue;
        }
        if (j.verdict == SlurmTaskVerdict::kEnded) {
          CampaignRunResult r = j.result;
          r.seed = (*jobs_)[*it].seed;
          ++(r.aborted ? tally.aborted : r.completed ? tally.done : tally.failed);
          done(*it, r);
        } else {
          ++tally.never;
        }
        it = outstanding.erase(it);
      }
      char status[200];
      std::snprintf(status, sizeof(status), "slurm: %zu pending, %zu running, %zu done, %zu failed, %zu aborted", pending,
                    running, tally.done, tally.failed, tally.aborted);
      if (status != last_status) {
        std::printf("%s\n", status);
        std::fflush(stdout);
        last_status = status;
        interval_s = kMinPollS;
      } else {
        interval_s = std::min(interval_s + 1.0, kMaxPollS);
      }
      if (!outstanding.empty()) sleepFor(interval_s);
    }
    if (tally.never > 0) {
      std::printf("campaign: %zu run(s) never started (cancelled while waiting); `aerobat campaign --resume %s "
                  "--rerun-missing` submits them\n",
                  tally.never, out_.string().c_str());
    }
  }

  /// squeue's states of the tasks, with accounting's for those the controller forgot (past
  /// MinJobAge); std::nullopt when squeue did not answer.
  std::optional<SlurmTaskStates> queueStates(const std::vector<std::optional<Task>>& tasks,
                                             const std::set<std::size_t>& outstanding) const {
    auto states = client_.queue(arrayIds());
    if (!states || !config_.accounting) return states;
    const bool forgotten = std::any_of(outstanding.begin(), outstanding.end(),
                                       [&](std::size_t i) { return states->count(tasks[i]->key) == 0; });
    if (forgotten) {
      for (const auto& [k, v] : client_.accounting(arrayIds())) states->emplace(k, v);
    }
    return states;
  }

  /// How job `i` (its latest task `task`) stands.
  SlurmTaskJudgement judge(std::size_t i, const Task& task, const SlurmTaskStates& states, bool cancelled,
                           bool past_grace) {
    SlurmTaskEvidence e;
    if (const auto st = states.find(task.key); st != states.end()) e.state = st->second;
    // A queued or running task's log says nothing yet (and thousands of them cost a shared
    // filesystem lookups): read it once Slurm says the task ended, or no longer knows it.
    if (!e.state.empty() && !isFinalSlurmState(e.state) && !past_grace) {
      SlurmTaskJudgement j;
      j.verdict = isPendingSlurmState(e.state) ? SlurmTaskVerdict::kPending : SlurmTaskVerdict::kRunning;
      return j;
    }
    readSlurmTaskLog(task.log, e);
    SlurmTaskJudgement j = judgeSlurmTask(e, (*jobs_)[i].dir, cancelled);
    const bool unrecorded = !e.started || (!e.exit_code && e.stepd_note.empty());
    if (j.verdict == SlurmTaskVerdict::kEnded && isFinalSlurmState(e.state) && e.state != "CANCELLED" && unrecorded) {
      // Ended, but its log is not (yet) visible here.
      const auto first = awaiting_record_.emplace(i, Clock::now()).first->second;
      if (std::chrono::duration<double>(Clock::now() - first).count() < kRecordGraceS) j.verdict = SlurmTaskVerdict::kRunning;
    }
    const bool open = j.verdict == SlurmTaskVerdict::kRunning || j.verdict == SlurmTaskVerdict::kPending;
    if (past_grace && (open || (e.state.empty() && unrecorded))) {
      j.verdict = e.started ? SlurmTaskVerdict::kEnded : SlurmTaskVerdict::kNeverRan;
      j.result = collectRunFolder((*jobs_)[i].dir, false, "cancelled; had not ended when the campaign stopped waiting");
      j.result.aborted = true;
    }
    return j;
  }

  /// Sleep, waking early when the campaign is interrupted.
  static void sleepFor(double s) {
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
    while (Clock::now() < until && !campaignInterrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  const CampaignArgs& args_;
  const std::vector<CampaignCell>& cells_;
  bool resuming_ = false;
  std::filesystem::path out_, slurm_dir_;
  SlurmRecord record_;
  SlurmClient client_;
  SlurmConfig config_;
  const std::vector<CampaignJob>* jobs_ = nullptr;
  std::map<std::size_t, Clock::time_point> awaiting_record_;  ///< jobs ended without a visible end record, since
};

}  // namespace

std::unique_ptr<CampaignBackend> makeSlurmBackend(const CampaignArgs& args, const std::vector<CampaignCell>& cells,
                                                  const std::filesystem::path& exe) {
  return std::make_unique<SlurmBackend>(args, cells, exe);
}

CampaignArgs recordedSlurmCampaign(const CampaignArgs& given) {
  const std::filesystem::path dir = std::filesystem::absolute(given.resume_dir).lexically_normal();
  const SlurmRecord rec = loadRecord(dir);
  CampaignArgs a = rec.args;
  std::error_code ec;
  if (!std::filesystem::equivalent(std::filesystem::path(a.out_dir), dir, ec)) {
    throw core::ConfigError("--resume " + given.resume_dir + ": the campaign there was submitted with --out " + a.out_dir +
                            ", where its runs write; resume it there");
  }
  a.resume_dir = given.resume_dir;
  a.rerun_missing = given.rerun_missing;
  if (given.jobs_given) {
    a.jobs = given.jobs;
    a.jobs_given = true;
  }
  if (!given.slurm_partition.empty()) a.slurm_partition = given.slurm_partition;
  if (!given.slurm_time.empty()) a.slurm_time = given.slurm_time;
  if (!given.slurm_args.empty()) a.slurm_args = given.slurm_args;
  return a;
}

}  // namespace aerobat::apps
