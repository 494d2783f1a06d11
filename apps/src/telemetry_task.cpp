#include "aerobat/apps/telemetry_task.hpp"

namespace aerobat::apps {

TelemetryTask::TelemetryTask(const middleware::TaskConfig& config, const Options& options, Ports ports,
                             const middleware::Executor& executor, std::unique_ptr<DdsBridge> dds,
                             FlightRecorder* recorder)
    : middleware::Task(config),
      o_(options),
      ports_(std::move(ports)),
      executor_(executor),
      next_print_(std::chrono::steady_clock::now() + std::chrono::seconds(1)),
      dds_(std::move(dds)),
      stats_period_ns_(core::periodFromRateHz(options.task_stats_hz)),
      map_period_ns_(core::periodFromRateHz(options.map_hz)),
      camera_period_ns_(core::periodFromRateHz(options.camera_hz)),
      log_camera_period_ns_(options.log_camera_hz > 0.0 ? core::periodFromRateHz(options.log_camera_hz) : 0),
      recorder_(recorder) {
  log_.truth.reserve(options.reserve_samples);
  log_.estimates.reserve(options.reserve_samples);
  log_.commands.reserve(options.reserve_samples);
}

namespace {
template <typename Q, typename V>
void drainInto(Q& q, V& out) {
  while (auto* item = q.front()) {
    out.push_back(std::move(*item));
    q.pop();
  }
}
}  // namespace

void TelemetryTask::drainAll() {
  drainInto(ports_.truth_log, log_.truth);
  drainInto(ports_.estimate_log, log_.estimates);
  drainInto(ports_.command_log, log_.commands);
  drainInto(ports_.plan_log, log_.plans);
  for (EventReader* q : {&ports_.sim_events, &ports_.estimation_events, &ports_.planning_events,
                         &ports_.control_events}) {
    drainInto(*q, log_.events);
  }
  drainInto(ports_.monitor_events, log_.events);
  FramePtr frame;
  if (ports_.camera.connected() && ports_.camera.tryRead(frame) && frame) latest_frame_ = std::move(frame);
  if (recorder_ && log_camera_period_ns_ > 0 && latest_frame_ && latest_frame_ != recorded_frame_ &&
      latest_frame_->header.t_sample_ns >= next_log_camera_ns_) {
    new_frames_.push_back(latest_frame_);
    recorded_frame_ = latest_frame_;
    next_log_camera_ns_ = latest_frame_->header.t_sample_ns + log_camera_period_ns_;
  }
  MapPtr map;
  if (ports_.map.tryRead(map) && map) {
    if (recorder_) new_maps_.push_back(map);
    log_.map = std::move(map);
  }
}

void TelemetryTask::handOver() {
  if (!recorder_) return;
  const Marks now = marks();
  batch_.truth.assign(log_.truth.begin() + static_cast<std::ptrdiff_t>(recorded_.truth), log_.truth.end());
  batch_.estimates.assign(log_.estimates.begin() + static_cast<std::ptrdiff_t>(recorded_.estimates),
                          log_.estimates.end());
  batch_.plans.assign(log_.plans.begin() + static_cast<std::ptrdiff_t>(recorded_.plans), log_.plans.end());
  batch_.events.assign(log_.events.begin() + static_cast<std::ptrdiff_t>(recorded_.events), log_.events.end());
  batch_.maps.swap(new_maps_);
  new_maps_.clear();
  batch_.task_stats.swap(new_stats_);
  new_stats_.clear();
  batch_.frames.swap(new_frames_);
  new_frames_.clear();
  recorder_->submit(batch_);
  recorded_ = now;
}

void TelemetryTask::printProgress() {
  if (o_.quiet || log_.truth.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_print_) return;
  next_print_ += std::chrono::seconds(1);
  if (next_print_ < now) next_print_ = now + std::chrono::seconds(1);
  const TruthSample& t = log_.truth.back();
  const Eigen::Vector3d p = t.x.segment<3>(core::sx::kPos);
  std::uint64_t misses = 0;
  for (const auto& s : executor_.snapshots()) misses += s.deadline_misses;
  std::printf("t=%6.2f s  pos [%6.2f %6.2f %5.2f]  goal %6.2f m  speed %5.2f m/s  clearance %5.2f m  misses %llu\n",
              core::nsToSeconds(t.header.t_sample_ns), p.x(), p.y(), p.z(), (p - o_.goal_W).norm(),
              t.x.segment<3>(core::sx::kVel).norm(), t.clearance_m, static_cast<unsigned long long>(misses));
  std::fflush(stdout);
}

void TelemetryTask::publish(const Marks& from, core::TimeNs t_run_ns, bool force) {
  if (!dds_) return;
  dds_->setEpochNs(executor_.epochNs());
  for (std::size_t i = from.truth; i < log_.truth.size(); ++i) dds_->publishTruth(log_.truth[i]);
  for (std::size_t i = from.estimates; i < log_.estimates.size(); ++i) dds_->publishEstimate(log_.estimates[i]);
  for (std::size_t i = from.commands; i < log_.commands.size(); ++i) dds_->publishCommand(log_.commands[i]);
  for (std::size_t i = from.plans; i < log_.plans.size(); ++i) {
    if (log_.plans[i]) dds_->publishPlan(*log_.plans[i]);
  }
  for (std::size_t i = from.events; i < log_.events.size(); ++i) dds_->publishEvent(log_.events[i]);
  if (log_.map && (log_.map != published_map_ || t_run_ns >= next_map_ns_)) {
    dds_->publishMap(*log_.map);
    Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
    if (!log_.estimates.empty()) {
      p_W = log_.estimates.back().x.segment<2>(core::sx::kPos);
    } else if (!log_.truth.empty()) {
      p_W = log_.truth.back().x.segment<2>(core::sx::kPos);
    }
    dds_->publishFrontiers(*log_.map, p_W);
    published_map_ = log_.map;
    next_map_ns_ = t_run_ns + map_period_ns_;
  }
  if (o_.dds_camera && latest_frame_ && latest_frame_ != published_frame_ && t_run_ns >= next_camera_ns_) {
    dds_->publishImage(*latest_frame_);
    published_frame_ = latest_frame_;
    next_camera_ns_ = t_run_ns + camera_period_ns_;
  }
  if (force || t_run_ns >= next_stats_ns_) {
    dds_->publishTaskStats(executor_.snapshots(), t_run_ns);
    // Keep the release grid; after a stall, restart it from now.
    next_stats_ns_ += stats_period_ns_;
    if (next_stats_ns_ <= t_run_ns) next_stats_ns_ = t_run_ns + stats_period_ns_;
  }
}

void TelemetryTask::recordStats(core::TimeNs t_run_ns, bool force) {
  if (!recorder_ || (!force && t_run_ns < next_record_stats_ns_)) return;
  new_stats_.push_back({t_run_ns, executor_.snapshots()});
  next_record_stats_ns_ += stats_period_ns_;
  if (next_record_stats_ns_ <= t_run_ns) next_record_stats_ns_ = t_run_ns + stats_period_ns_;
}

void TelemetryTask::step(core::TimeNs t_release_ns) {
  last_release_ns_ = t_release_ns;
  const Marks before = marks();
  drainAll();
  publish(before, t_release_ns, false);
  recordStats(t_release_ns, false);
  handOver();
  printProgress();
}

void TelemetryTask::finish() {
  const Marks before = marks();
  drainAll();  // everything the other tasks committed before they stopped
  publish(before, last_release_ns_, true);
  recordStats(last_release_ns_, true);
  handOver();
  log_.dropped_logs = ports_.truth_log.rejectedPushes() + ports_.estimate_log.rejectedPushes() +
                      ports_.command_log.rejectedPushes() + ports_.plan_log.rejectedPushes();
}

}  // namespace aerobat::apps
