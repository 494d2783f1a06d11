#include "aerobat/middleware/thread_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace aerobat::middleware {
namespace {

constexpr std::size_t kMaxThreadName = 15;
constexpr int kCapIpcLock = 14;  // linux/capability.h

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
constexpr bool kUnderSanitizer = true;
#else
constexpr bool kUnderSanitizer = false;
#endif
#else
constexpr bool kUnderSanitizer = false;
#endif

std::string errnoText(int err) {
  std::ostringstream os;
  os << strerrordesc_np(err) << " (" << strerrorname_np(err) << ")";
  return os.str();
}

bool hasCapability(int cap) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("CapEff:", 0) == 0) {
      const unsigned long long mask = std::strtoull(line.c_str() + 7, nullptr, 16);
      return ((mask >> cap) & 1ULL) != 0;
    }
  }
  return false;
}

}  // namespace

std::string threadNameForTask(const std::string& task_name) {
  std::string name = "ab-" + task_name;
  if (name.size() > kMaxThreadName) name.resize(kMaxThreadName);
  return name;
}

ThreadSetupResult setupCurrentThread(const std::string& thread_name, int priority, int cpu) {
  ThreadSetupResult r;
  r.thread_name = thread_name.substr(0, kMaxThreadName);
  std::ostringstream text;
  text << r.thread_name << ":";

  const int name_err = pthread_setname_np(pthread_self(), r.thread_name.c_str());
  r.name_ok = name_err == 0;
  if (!r.name_ok) text << " naming failed: " << errnoText(name_err) << ";";

  // The default 50 us timer slack would delay every default-policy wake-up (SCHED_FIFO
  // threads get none anyway).
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) != 0)
    text << " timer slack refused: " << errnoText(errno) << ";";

  r.fifo_requested = priority > 0;
  if (r.fifo_requested) {
    sched_param param{};
    param.sched_priority = priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    r.fifo_ok = err == 0;
    text << " SCHED_FIFO " << priority
         << (r.fifo_ok ? " ok" : " refused: " + errnoText(err) + ", default policy");
  } else {
    text << " default policy (priority 0)";
  }

  r.affinity_requested = cpu >= 0;
  if (r.affinity_requested) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu), &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    r.affinity_ok = err == 0;
    text << ", cpu " << cpu << (r.affinity_ok ? " ok" : " refused: " + errnoText(err) + ", any cpu");
  } else {
    text << ", any cpu";
  }
  r.text = text.str();
  return r;
}

MemoryLockResult tryLockAllMemory() {
  MemoryLockResult r;
  if (kUnderSanitizer) {
    r.text = "mlockall: skipped under a sanitizer build";
    return r;
  }
  rlimit lim{};
  const bool unlimited = getrlimit(RLIMIT_MEMLOCK, &lim) == 0 && lim.rlim_cur == RLIM_INFINITY;
  if (!unlimited && !hasCapability(kCapIpcLock)) {
    std::ostringstream os;
    os << "mlockall: skipped: RLIMIT_MEMLOCK is " << lim.rlim_cur / 1024
       << " kB and no CAP_IPC_LOCK (MCL_FUTURE would make allocations beyond it fail)";
    r.text = os.str();
    return r;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    r.text = "mlockall: refused: " + errnoText(errno);
    return r;
  }
  r.ok = true;
  r.text = "mlockall: ok (MCL_CURRENT | MCL_FUTURE)";
  return r;
}

}  // namespace aerobat::middleware
