#include "aerobat/middleware/task_stats.hpp"

#include <cstdint>
#include <cstdio>

namespace aerobat::middleware {
namespace {

void appendRaw(std::string& out, const char* key, const char* value) {
  if (out.size() > 1) out += ", ";
  out += '"';
  out += key;
  out += "\": ";
  out += value;
}

void appendField(std::string& out, const char* key, double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  appendRaw(out, key, buf);
}

void appendField(std::string& out, const char* key, std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%llu", static_cast<unsigned long long>(v));
  appendRaw(out, key, buf);
}

}  // namespace

TaskStatsSnapshot TaskStats::snapshot() const {
  TaskStatsSnapshot s;
  s.name = name_;
  s.rate_hz = rate_hz_;
  s.deadline_ms = core::nsToMs(deadline_ns_);
  s.cycles = cycles();
  s.deadline_misses = deadlineMisses();
  s.overruns = overruns();
  s.exec_p50_us = core::nsToUs(exec_.percentileNs(0.50));
  s.exec_p99_us = core::nsToUs(exec_.percentileNs(0.99));
  s.exec_max_us = core::nsToUs(exec_.maxNs());
  s.jitter_p99_us = core::nsToUs(jitter_.percentileNs(0.99));
  s.jitter_max_us = core::nsToUs(jitter_.maxNs());
  return s;
}

std::string toJson(const TaskStatsSnapshot& s) {
  std::string out = "{";
  appendField(out, "rate_hz", s.rate_hz);
  appendField(out, "deadline_ms", s.deadline_ms);
  appendField(out, "cycles", s.cycles);
  appendField(out, "deadline_misses", s.deadline_misses);
  appendField(out, "overruns", s.overruns);
  appendField(out, "exec_p50_us", s.exec_p50_us);
  appendField(out, "exec_p99_us", s.exec_p99_us);
  appendField(out, "exec_max_us", s.exec_max_us);
  appendField(out, "jitter_p99_us", s.jitter_p99_us);
  appendField(out, "jitter_max_us", s.jitter_max_us);
  out += "}";
  return out;
}

}  // namespace aerobat::middleware
