#pragma once
/// \file telemetry_task.hpp
/// The `telemetry` task (not real-time, DESIGN.md §4): drains every log channel and event
/// queue into memory, prints one progress line per wall-clock second, and — through its
/// DdsBridge, when DDS runs — publishes the topics of DESIGN.md §6: every truth, estimate,
/// command and plan record it drains (so the state topics carry the producer's rate, in
/// bursts of one telemetry period), every event as it arrives (deadline misses and
/// overruns from the DeadlineMonitor, infeasible plans, collision, goal, ...), task
/// statistics at dds.task_stats_hz and the map with its frontiers whenever a new snapshot
/// arrives and at least at dds.map_hz, and (dds.camera: true) the newest left image at most at
/// dds.camera_hz (the flight log gets it at most at flight_log.camera_hz). It is the only task that does I/O or calls DDS. Each
/// cycle it hands what it drained to the flight recorder (when the run has one), whose own
/// thread writes it: the records, every new map snapshot and the task statistics at
/// dds.task_stats_hz. Everything it collected is read by the run command after run() returns.

#include <chrono>
#include <cstdio>
#include <vector>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/dds_bridge.hpp"
#include "aerobat/apps/flight_recorder.hpp"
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
  struct Options {
    Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  ///< for the progress line
    double task_stats_hz = 2.0;                        ///< aerobat/task_stats rate
    double map_hz = 1.0;                               ///< aerobat/map and frontiers, at least
    double camera_hz = 10.0;                           ///< aerobat/camera/left, at most
    bool dds_camera = false;                           ///< publish aerobat/camera/left (dds.camera)
    double log_camera_hz = 0.0;                        ///< frames to the recorder, at most; 0: none
    std::size_t reserve_samples = 0;                   ///< log capacity reserved up front
    bool quiet = false;                                ///< no progress line
  };
  struct Ports {
    middleware::QueueReader<TruthSample, 4096> truth_log;
    middleware::QueueReader<EstimateMsg, 4096> estimate_log;
    middleware::QueueReader<CommandMsg, 4096> command_log;
    middleware::QueueReader<PlanPtr, 256> plan_log;
    middleware::MailboxReader<MapPtr> map;
    /// The newest stereo frame (connected when frames are rendered and go to DDS, dds.camera,
    /// or to the flight log, flight_log.camera_hz).
    middleware::MailboxReader<FramePtr> camera = {};
    EventReader sim_events, estimation_events, planning_events, control_events;
    middleware::QueueReader<core::Event, middleware::DeadlineMonitor::kEventCapacity> monitor_events;
  };
  /// `executor` gives the task statistics; `dds` (may be null: DDS off) is owned by the task
  /// and used only from its step()/finish(); `recorder` (may be null: no outputs) outlives
  /// the task.
  TelemetryTask(const middleware::TaskConfig& config, const Options& options, Ports ports,
                const middleware::Executor& executor, std::unique_ptr<DdsBridge> dds = nullptr,
                FlightRecorder* recorder = nullptr);
  void step(core::TimeNs t_release_ns) override;
  void finish() override;

  /// After run() only.
  [[nodiscard]] FlightLog& log() noexcept { return log_; }
  /// Main thread, before or after run(): an event raised outside the flight (e.g. DDS
  /// unavailable, the run aborted); after run(), follow with handOver().
  void addEvent(const core::Event& e) { log_.events.push_back(e); }
  /// Give the recorder every record it has not had yet (step() and finish() do).
  void handOver();
  /// True when the topics are being published.
  [[nodiscard]] bool ddsActive() const noexcept { return dds_ != nullptr; }

 private:
  /// Sizes of the log vectors before a drain: what lies past them is new.
  struct Marks {
    std::size_t truth = 0, estimates = 0, commands = 0, plans = 0, events = 0;
  };
  [[nodiscard]] Marks marks() const noexcept {
    return {log_.truth.size(), log_.estimates.size(), log_.commands.size(), log_.plans.size(), log_.events.size()};
  }
  void drainAll();
  /// Publish everything drained since `from`; `force` publishes task stats regardless of rate.
  void publish(const Marks& from, core::TimeNs t_run_ns, bool force);
  void printProgress();
  /// Queue the task statistics for the recorder at task_stats_hz (`force`: regardless of rate).
  void recordStats(core::TimeNs t_run_ns, bool force);

  Options o_;
  Ports ports_;
  const middleware::Executor& executor_;
  FlightLog log_;
  std::chrono::steady_clock::time_point next_print_;
  std::unique_ptr<DdsBridge> dds_;
  core::TimeNs stats_period_ns_, map_period_ns_, camera_period_ns_;
  core::TimeNs next_stats_ns_ = 0, next_map_ns_ = 0, next_camera_ns_ = 0, last_release_ns_ = 0;
  core::TimeNs log_camera_period_ns_ = 0, next_log_camera_ns_ = 0;
  FramePtr latest_frame_;       ///< the newest frame read from the camera mailbox
  FramePtr published_frame_;    ///< the frame last published on DDS
  FramePtr recorded_frame_;     ///< the frame last handed to the recorder
  std::vector<FramePtr> new_frames_;  ///< frames for the recorder since the last hand-over
  FlightRecorder* recorder_;
  Marks recorded_;      ///< what the recorder has had
  RecordBatch batch_;   ///< reused for each hand-over
  std::vector<MapPtr> new_maps_;             ///< snapshots drained since the last hand-over
  std::vector<TaskStatsRecord> new_stats_;   ///< statistics taken since the last hand-over
  core::TimeNs next_record_stats_ns_ = 0;
  MapPtr published_map_;  ///< the snapshot last published (kept alive so the comparison is sound)
};

}  // namespace aerobat::apps
