#pragma once
/// \file thread_setup.hpp
/// Real-time set-up of the calling thread (name, SCHED_FIFO priority, CPU affinity) and of
/// the process (mlockall), each tried and reported: what succeeded, or why it was refused.
/// Nothing here throws; a refusal means "continue without" (DESIGN.md §4).

#include <string>

namespace aerobat::middleware {

/// What setupCurrentThread() achieved.
struct ThreadSetupResult {
  std::string thread_name;  ///< name given to the thread (<= 15 chars)
  bool name_ok = false;
  bool fifo_requested = false;  ///< priority > 0 was asked for
  bool fifo_ok = false;
  bool affinity_requested = false;
  bool affinity_ok = false;
  std::string text;  ///< one line for the start-up print
};

/// What tryLockAllMemory() achieved.
struct MemoryLockResult {
  bool ok = false;
  std::string text;  ///< one line for the start-up print
};

/// "ab-" + task name, truncated to the 15 characters pthread_setname_np allows.
[[nodiscard]] std::string threadNameForTask(const std::string& task_name);

/// Name the calling thread and try SCHED_FIFO at `priority` (0: leave the policy alone) and
/// pinning to `cpu` (-1: leave the affinity alone). Call on the thread itself.
[[nodiscard]] ThreadSetupResult setupCurrentThread(const std::string& thread_name, int priority, int cpu);

/// mlockall(MCL_CURRENT | MCL_FUTURE), tried only where it cannot make later allocations
/// fail: with CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK (otherwise MCL_FUTURE turns every
/// allocation beyond the limit into an out-of-memory error), and never under a sanitizer
/// (locking its terabytes of shadow mappings would exhaust memory).
[[nodiscard]] MemoryLockResult tryLockAllMemory();

}  // namespace aerobat::middleware
