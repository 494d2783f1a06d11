#pragma once
/// \file telemetry_task.hpp
/// The `telemetry` task (not real-time, DESIGN.md §4): drains every log channel and event
/// queue into memory, prints one progress line per wall-clock second, and — from the DDS
/// bridge, when it runs — publishes the topics. It is the only task that does I/O.
/// Everything it collected is read by the run command after run() returns.

#include <chrono>
#include <cstdio>
#include <vector>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"
#include "aerobat/middleware/deadline_monitor.hpp"
#include "aerobat/middleware/executor.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

/// What a run leaves behind, collected by telemetry.
struct FlightLog {
  std::vector<TruthSample> truth;
  std::vector<EstimateMsg> estimates;
  std::vector<CommandMsg> commands;
  std::vector<PlanPtr> plans;
  std::vector<core::Event> events;
  MapPtr map;
  /// The observed OcTree at the end of the run (map: observed; set by the run command).
  std::shared_ptr<const mapping::OctomapMapper> observed_tree;
  std::uint64_t dropped_logs = 0;  ///< log records rejected by full queues
};

class TelemetryTask final : public middleware::Task {
 public:
  /// `monitor_events` is the DeadlineMonitor's output queue (consumer: this task).
  TelemetryTask(const Mission& mission, Channels& channels, const middleware::Executor& executor,
                middleware::DeadlineMonitor::EventQueue& monitor_events, bool quiet);
  void step(core::TimeNs t_release_ns) override;
  void finish() override;

  /// After run() only.
  [[nodiscard]] FlightLog& log() noexcept { return log_; }

 private:
  void drainAll();
  void printProgress();

  const Mission& mission_;
  Channels& ch_;
  const middleware::Executor& executor_;
  middleware::DeadlineMonitor::EventQueue& monitor_events_;
  bool quiet_;
  FlightLog log_;
  std::chrono::steady_clock::time_point next_print_;
};

}  // namespace aerobat::apps
