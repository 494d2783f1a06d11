// One array task of a Slurm campaign: its batch script, its line in the run list, what its log
// says and how the run ended (campaign_slurm.hpp).
#include <fstream>
#include <string>

#include "aerobat/apps/campaign_slurm.hpp"
#include "aerobat/apps/slurm_client.hpp"

namespace aerobat::apps {
namespace {

/// The mission keys whose values are file paths (ConfigNode::getPath in loadMission): a
/// relative one given with `--set` is relative to the submitting shell's folder, which a node
/// does not share.
constexpr const char* kMissionPathKeys[] = {"world", "airframe"};

bool isPathKey(const std::string& key) {
  for (const char* k : kMissionPathKeys) {
    if (key == k) return true;
  }
  return false;
}

std::string absoluteValue(const std::string& value, const std::filesystem::path& cwd) {
  const std::filesystem::path p(value);
  return p.is_absolute() ? value : (cwd / p).lexically_normal().string();
}

/// The states in which the cluster, not the run nor the user, ended the task.
std::string clusterKillReason(const std::string& state) {
  if (state == "TIMEOUT") return "its time limit (--slurm-time)";
  if (state == "OUT_OF_MEMORY") return "out of memory";
  if (state == "NODE_FAIL") return "node failure";
  if (state == "PREEMPTED") return "preempted";
  if (state == "BOOT_FAIL") return "the node failed to boot";
  if (state == "DEADLINE") return "its deadline";
  if (state == "REVOKED") return "revoked";
  return "";
}

/// The state a task must have ended in, from its log, when Slurm no longer knows it.
std::string stateFromLog(const SlurmTaskEvidence& e) {
  const std::string& n = e.stepd_note;
  if (n.find("DUE TO TIME LIMIT") != std::string::npos) return "TIMEOUT";
  if (n.find("DUE TO NODE FAIL") != std::string::npos) return "NODE_FAIL";
  if (n.find("DUE TO PREEMPTION") != std::string::npos) return "PREEMPTED";
  if (n.find("oom-kill") != std::string::npos) return "OUT_OF_MEMORY";
  if (n.find("CANCELLED AT") != std::string::npos) return "CANCELLED";
  if (e.exit_code) return *e.exit_code == 0 ? "COMPLETED" : "FAILED";
  return "";
}

std::string exitText(const SlurmTaskEvidence& e) {
  return e.exit_code ? "exit code " + std::to_string(*e.exit_code) : "no end record";
}

}  // namespace

void readSlurmTaskLog(const std::filesystem::path& log, SlurmTaskEvidence& e) {
  std::ifstream in(log);
  if (!in) return;
  e.started = true;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("aerobat-task: end ", 0) == 0) {
      const auto x = line.find("exit="), w = line.find("wall_ns=");
      try {
        if (x != std::string::npos) e.exit_code = std::stoi(line.substr(x + 5));
        if (w != std::string::npos) e.wall_s = static_cast<double>(std::stoll(line.substr(w + 8))) * 1e-9;
      } catch (const std::exception&) {
        e.exit_code.reset();  // a torn record: as if it had none
      }
    } else if ((line.find("*** JOB") != std::string::npos && line.find("CANCELLED AT") != std::string::npos) ||
               line.find("oom-kill") != std::string::npos) {
      e.stepd_note = line;
    }
  }
}

SlurmTaskJudgement judgeSlurmTask(const SlurmTaskEvidence& e, const std::filesystem::path& dir, bool interrupted) {
  SlurmTaskJudgement j;
  const std::string state = e.state.empty() ? stateFromLog(e) : e.state;
  if (!state.empty() && isPendingSlurmState(state)) return j;
  if (!state.empty() && !isFinalSlurmState(state)) {
    j.verdict = SlurmTaskVerdict::kRunning;
    return j;
  }
  j.verdict = SlurmTaskVerdict::kEnded;
  CampaignRunResult& r = j.result;
  if (!e.started) {
    if (state.empty() || state == "CANCELLED") {
      // Cancelled while waiting (or gone from the queue without a trace): never flown.
      if (interrupted) {
        j.verdict = SlurmTaskVerdict::kNeverRan;
        return j;
      }
      r.failure = state.empty() ? "never started (gone from the Slurm queue)" : "cancelled before it started";
      r.aborted = true;
    } else {
      r.failure = "Slurm: " + state + " before the run started";
    }
    return j;
  }
  if (state == "CANCELLED") {
    r = collectRunFolder(dir, false, "cancelled (scancel), " + exitText(e));
    r.aborted = true;
  } else if (const std::string why = clusterKillReason(state); !why.empty()) {
    r = collectRunFolder(dir, false, "killed by Slurm: " + state + " (" + why + "), " + exitText(e));
  } else if (state.empty()) {
    r = collectRunFolder(dir, false, "the task left the Slurm queue without an end record (its node or job step died?)");
  } else if (!e.exit_code) {
    r = collectRunFolder(dir, false, "Slurm: " + state + ", no end record in the task's log");
  } else {
    r = collectRunFolder(dir, *e.exit_code == 0, exitText(e));
    // A signal the user sent the run while this campaign was stopping, as locally.
    r.aborted = !r.completed && interrupted && *e.exit_code > 128;
  }
  r.wall_s = e.wall_s;
  return j;
}

std::string slurmTaskScript() {
  return R"SH(#!/bin/bash
# Written by `aerobat campaign --backend slurm`. Array task i flies the run on line
# $2 + i + 1 of the run list $1: the run's folder, then its `aerobat run` command (every word
# shell-quoted). The run's stdout and stderr go to run.log in its folder; this task's Slurm
# log gets a start and an end record (the run's exit code and wall time) the campaign reads.
set -u
line_no=$(( $2 + SLURM_ARRAY_TASK_ID + 1 ))
line=$(sed -n "${line_no}p" "$1")
if [ -z "$line" ]; then
  echo "aerobat-task: no line $line_no in $1"
  exit 2
fi
eval "set -- $line"
dir=$1
shift
echo "aerobat-task: start line=$line_no host=$(hostname) dir=$dir"
# A summary an earlier attempt of this run left must not pass for this attempt's.
rm -f "$dir/summary.json"
# Slurm signals every process of the task (scancel, time limit): the run stops and writes its
# outputs; this shell runs the trap once the run has ended, and still writes the end record.
trap 'echo "aerobat-task: signalled"' TERM INT HUP
start=$(date +%s%N)
"$@" > "$dir/run.log" 2>&1
rc=$?
end=$(date +%s%N)
echo "aerobat-task: end exit=$rc wall_ns=$((end - start))"
exit "$rc"
)SH";
}

std::string slurmRunListLine(const std::filesystem::path& dir, const std::vector<std::string>& command) {
  std::string line = shellWord(dir.string());
  for (const auto& w : command) line += " " + shellWord(w);
  return line;
}

CampaignArgs absoluteCampaignPaths(const CampaignArgs& args, const std::filesystem::path& cwd) {
  CampaignArgs a = args;
  a.mission = absoluteValue(args.mission, cwd);
  for (auto& s : a.sets) {
    const auto eq = s.find('=');
    if (eq != std::string::npos && isPathKey(s.substr(0, eq))) s = s.substr(0, eq + 1) + absoluteValue(s.substr(eq + 1), cwd);
  }
  return a;
}

CampaignCell absoluteCellPaths(const CampaignCell& cell, const std::filesystem::path& cwd) {
  CampaignCell c = cell;
  for (auto& [k, v] : c) {
    if (isPathKey(k)) v = absoluteValue(v, cwd);
  }
  return c;
}

}  // namespace aerobat::apps
