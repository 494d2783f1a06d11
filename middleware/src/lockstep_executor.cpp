#include "aerobat/middleware/lockstep_executor.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

namespace aerobat::middleware {

/// Where one task stands: its next release, or the commit of the cycle it just stepped.
struct LockstepExecutor::Pending {
  std::int64_t index = 0;   ///< grid index of the next release, or of the cycle awaiting commit
  std::uint64_t cycle = 0;  ///< cycles released so far
  bool awaiting_commit = false;
  core::TimeNs t_commit_ns = 0;
  core::TimeNs virtual_exec_ns = 0;
  core::TimeNs measured_ns = 0;  ///< wall time of step() (commit() added later)
};

void LockstepExecutor::run(core::TimeNs duration_ns) {
  beginRun();
  const std::size_t n = taskCount();
  std::vector<Pending> state(n);
  announceStarted({"lockstep: virtual time, " + std::to_string(n) + " tasks on one thread"});

  constexpr core::TimeNs kNone = std::numeric_limits<core::TimeNs>::max();
  bool failed = false;
  while (true) {
    // Earliest commit and earliest release; strict < keeps the lowest index on ties.
    std::size_t commit_i = n;
    std::size_t release_i = n;
    core::TimeNs t_commit = kNone;
    core::TimeNs t_release = kNone;
    const bool releasing = !failed && !stopRequested();
    for (std::size_t i = 0; i < n; ++i) {
      const Pending& p = state[i];
      if (p.awaiting_commit) {
        if (p.t_commit_ns < t_commit) {
          t_commit = p.t_commit_ns;
          commit_i = i;
        }
      } else if (releasing) {
        const core::TimeNs t = slot(i).grid.releaseNs(p.index);
        if (t < duration_ns && t < t_release) {
          t_release = t;
          release_i = i;
        }
      }
    }
    if (commit_i == n && release_i == n) break;
    // Commits first at equal times: an output visible at t is seen by tasks released at t.
    const bool ok = (commit_i != n && t_commit <= t_release)
                        ? commitCycle(slot(commit_i), state[commit_i])
                        : releaseCycle(slot(release_i), state[release_i]);
    failed = failed || !ok;
  }
  finishAll();
}

bool LockstepExecutor::releaseCycle(Slot& s, Pending& p) {
  const core::TimeNs t_release = s.grid.releaseNs(p.index);
  clock_.set(t_release);
  ++p.cycle;
  const core::TimeNs t0 = MonotonicClock::rawNs();
  const core::TimeNs cpu0 = exec_time_ == ExecTime::kMeasured ? ThreadCpuClock::rawNs() : 0;
  try {
    s.task->step(t_release);
  } catch (...) {
    // A failed step is not committed; the run stops releasing and flushes the others.
    if (!s.error) s.error = std::current_exception();
    return false;
  }
  p.measured_ns = MonotonicClock::rawNs() - t0;
  p.virtual_exec_ns = takeInjectedNs(s, p.cycle, t_release);
  if (exec_time_ == ExecTime::kMeasured) p.virtual_exec_ns += ThreadCpuClock::rawNs() - cpu0;
  const core::TimeNs wait_ns = s.task->outputsAtRelease()
                                   ? p.virtual_exec_ns
                                   : std::max(s.task->config().deadline_ns, p.virtual_exec_ns);
  p.t_commit_ns = t_release + wait_ns;
  p.awaiting_commit = true;
  return true;
}

bool LockstepExecutor::commitCycle(Slot& s, Pending& p) {
  clock_.set(p.t_commit_ns);
  bool ok = true;
  const core::TimeNs t0 = MonotonicClock::rawNs();
  try {
    s.task->commit(p.t_commit_ns);
  } catch (...) {
    if (!s.error) s.error = std::current_exception();
    ok = false;
  }
  const core::TimeNs measured_ns = p.measured_ns + (MonotonicClock::rawNs() - t0);
  const core::TimeNs t_release = s.grid.releaseNs(p.index);
  // Virtual execution: start at the release, end after the virtual execution time. The
  // histogram gets the wall time plus the injected time, or (measured) the virtual time.
  const core::TimeNs histogram_ns =
      exec_time_ == ExecTime::kMeasured ? p.virtual_exec_ns : measured_ns + p.virtual_exec_ns;
  p.index = completeCycle(s, p.cycle, p.index, t_release, t_release + p.virtual_exec_ns, histogram_ns).index;
  p.awaiting_commit = false;
  return ok;
}

}  // namespace aerobat::middleware
