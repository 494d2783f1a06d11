#include "aerobat/middleware/task_config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aerobat::middleware {
namespace {

constexpr double kMaxRateHz = 100'000.0;

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

int onlineCpuCount() noexcept {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : static_cast<int>(n);
}

TaskConfig TaskConfig::make(const std::string& name, double rate_hz, double deadline_ms, int priority,
                            int cpu) {
  if (!(rate_hz > 0.0 && rate_hz <= kMaxRateHz)) {
    throw core::ConfigError("task '" + name + "': rate_hz " + formatNumber(rate_hz) +
                            " is out of range (allowed: > 0 to " + formatNumber(kMaxRateHz) + ")");
  }
  if (!(deadline_ms > 0.0) || !std::isfinite(deadline_ms)) {
    throw core::ConfigError("task '" + name + "': deadline_ms " + formatNumber(deadline_ms) + " must be > 0");
  }
  TaskConfig c;
  c.name = name;
  c.period_ns = core::periodFromRateHz(rate_hz);
  c.deadline_ns = core::secondsToNs(deadline_ms * 1e-3);
  c.priority = priority;
  c.cpu = cpu;
  c.validate();
  return c;
}

TaskConfig TaskConfig::fromConfig(const core::ConfigNode& tasks_node, const std::string& name,
                                  const TaskConfig& defaults) {
  const core::ConfigNode node = tasks_node.child(name);
  TaskConfig c = defaults;
  c.name = name;
  const bool rate_given = node.has("rate_hz");
  const double rate_hz = node.getNumber("rate_hz", defaults.rateHz(), 0.0, kMaxRateHz);
  if (!(rate_hz > 0.0)) {
    node.fail("rate_hz", "value " + formatNumber(rate_hz) + " is out of range (allowed: > 0 to " +
                             formatNumber(kMaxRateHz) + ")");
  }
  c.period_ns = core::periodFromRateHz(rate_hz);
  const core::TimeNs default_deadline_ns =
      rate_given ? std::min(defaults.deadline_ns, c.period_ns) : defaults.deadline_ns;
  const double period_ms = core::nsToMs(c.period_ns);
  const double deadline_ms = node.getNumber("deadline_ms", core::nsToMs(default_deadline_ns), 0.0, period_ms);
  if (!(deadline_ms > 0.0)) {
    node.fail("deadline_ms", "value " + formatNumber(deadline_ms) + " is out of range (allowed: > 0 to " +
                                 formatNumber(period_ms) + ", the period)");
  }
  c.deadline_ns = std::min(core::secondsToNs(deadline_ms * 1e-3), c.period_ns);
  c.priority = static_cast<int>(node.getInt("priority", defaults.priority, 0, 99));
  c.cpu = static_cast<int>(node.getInt("cpu", defaults.cpu, -1, onlineCpuCount() - 1));
  c.validate();
  return c;
}

void TaskConfig::validate() const {
  const std::string who = "task '" + name + "': ";
  if (name.empty() || name.size() > kMaxNameLength) {
    throw core::ConfigError(who + "name must be 1 to " + std::to_string(kMaxNameLength) + " characters");
  }
  if (period_ns <= 0) throw core::ConfigError(who + "period must be > 0 ns");
  if (deadline_ns <= 0 || deadline_ns > period_ns) {
    throw core::ConfigError(who + "deadline " + formatNumber(core::nsToMs(deadline_ns)) +
                            " ms is out of range (allowed: > 0 to " + formatNumber(core::nsToMs(period_ns)) +
                            " ms, the period)");
  }
  if (priority < 0 || priority > 99) {
    throw core::ConfigError(who + "priority " + std::to_string(priority) +
                            " is out of range (allowed: 0 to 99)");
  }
  const int ncpu = onlineCpuCount();
  if (cpu < -1 || cpu >= ncpu) {
    throw core::ConfigError(who + "cpu " + std::to_string(cpu) + " is out of range (allowed: -1 to " +
                            std::to_string(ncpu - 1) + ")");
  }
}

std::string TaskConfig::describe() const {
  std::ostringstream os;
  os << name << ": " << rateHz() << " Hz, deadline " << deadlineMs() << " ms, ";
  if (priority > 0) {
    os << "SCHED_FIFO " << priority;
  } else {
    os << "default scheduling";
  }
  os << ", " << (cpu >= 0 ? "cpu " + std::to_string(cpu) : std::string("any cpu"));
  return os.str();
}

}  // namespace aerobat::middleware
