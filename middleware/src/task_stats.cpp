#include "aerobat/middleware/task_stats.hpp"

#include <nlohmann/json.hpp>

namespace aerobat::middleware {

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
  const nlohmann::ordered_json j{{"rate_hz", s.rate_hz},
                                 {"deadline_ms", s.deadline_ms},
                                 {"cycles", s.cycles},
                                 {"deadline_misses", s.deadline_misses},
                                 {"overruns", s.overruns},
                                 {"exec_p50_us", s.exec_p50_us},
                                 {"exec_p99_us", s.exec_p99_us},
                                 {"exec_max_us", s.exec_max_us},
                                 {"jitter_p99_us", s.jitter_p99_us},
                                 {"jitter_max_us", s.jitter_max_us}};
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace aerobat::middleware
