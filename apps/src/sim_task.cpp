#include "aerobat/apps/sim_task.hpp"

#include <cmath>

#include "aerobat/model/integrator.hpp"

namespace aerobat::apps {

namespace {
int everyNth(double sim_hz, double sensor_hz) {
  return std::max(1, static_cast<int>(std::lround(sim_hz / sensor_hz)));
}
}  // namespace

SimTask::SimTask(const middleware::TaskConfig& config, Options options, Ports ports,
                 std::function<void()> request_stop)
    : middleware::Task(config),
      o_(std::move(options)),
      ports_(std::move(ports)),
      request_stop_(std::move(request_stop)),
      dynamics_(o_.airframe),
      imu_(o_.imu, o_.seed),
      lidar_(*o_.world, o_.lidar, o_.seed),
      faults_(o_.faults),
      report_([this](const core::FaultSpec& f, core::FaultPhase phase, core::TimeNs t) { reportFault(f, phase, t); }),
      x_(o_.x0),
      u_(o_.u_trim),
      u_held_(o_.u_trim) {
  // Only produce what some consumer reads: the wiring leaves the other sensor ports unconnected.
  if (ports_.frames_to_mapping.connected() || ports_.frames_to_estimation.connected()) {
    camera_ = std::make_unique<sim::StereoCamera>(*o_.world, o_.camera, o_.seed);
  }
  if (ports_.landmarks.connected()) {
    landmark_camera_ = std::make_unique<sim::LandmarkCamera>(*o_.world, o_.camera, o_.seed);
  }
  const double sim_hz = this->config().rateHz();
  imu_every_ = everyNth(sim_hz, o_.imu.rate_hz);
  lidar_every_ = everyNth(sim_hz, o_.lidar.rate_hz);
  frame_period_ns_ = core::periodFromRateHz(o_.camera.rate_hz);
  time_limit_ns_ = core::secondsToNs(o_.time_limit_s);
}

void SimTask::integrate(core::TimeNs t_release_ns) {
  // The command that was visible over the last interval (zero-order hold).
  const auto cmd = ports_.command.read();
  if (cmd.generation > 0) u_ = model::clampInput(o_.airframe, cmd.value.u);
  const core::TimeNs period_ns = config().period_ns;
  const core::TimeNs gap_ns = t_release_ns - t_last_ns_;
  if (gap_ns > period_ns + period_ns / 2) {
    // Releases were skipped (the sim overran: a sim_stall). No command reached the actuators
    // in the gap: the surfaces held their deflections (rates 0) and the throttle its
    // setting, until the last period, which takes the newest command. Sub-steps per period
    // as ever, so the physics does not coarsen.
    const core::TimeNs held_ns = gap_ns - period_ns;
    core::InputVector u_held = u_held_;
    u_held.head<3>().setZero();
    const int periods = static_cast<int>(std::min<core::TimeNs>((held_ns + period_ns / 2) / period_ns, 100'000));
    x_ = model::rk4Step(dynamics_, x_, u_held, core::nsToSeconds(held_ns), o_.substeps * std::max(periods, 1));
    x_ = model::rk4Step(dynamics_, x_, u_, core::nsToSeconds(period_ns), o_.substeps);
  } else {
    x_ = model::rk4Step(dynamics_, x_, u_, core::nsToSeconds(gap_ns), o_.substeps);
  }
}

void SimTask::step(core::TimeNs t_release_ns) {
  if (outcome_.load(std::memory_order_relaxed) != Outcome::kRunning) return;
  if (t_last_ns_ >= 0) integrate(t_release_ns);
  u_held_ = u_;
  t_last_ns_ = t_release_ns;
  ++cycle_;
  if (!faults_.empty()) faults_.advance(t_release_ns, report_);

  const Eigen::Vector3d p_W = x_.segment<3>(core::sx::kPos);
  const double clearance = std::min({o_.world->signedDistance(p_W.x(), p_W.y()), p_W.z(),
                                     o_.world->wallHeight() - p_W.z()});
  min_clearance_m_ = std::min(min_clearance_m_, clearance);

  truth_.header = {t_release_ns, 0, ++seq_};
  truth_.x = x_;
  truth_.u_applied = u_;
  truth_.clearance_m = clearance;

  have_imu_ = (cycle_ - 1) % static_cast<std::uint64_t>(imu_every_) == 0;
  if (have_imu_) {
    imu_sample_ = imu_.measure(t_release_ns, dynamics_.specificForce_B(x_, u_), x_.segment<3>(core::sx::kOmega));
    imu_sample_.header.seq = seq_;
    if (!faults_.empty()) faults_.corruptImu(imu_sample_);
  }
  const double yaw = x_[core::sx::kEuler + 2];
  have_scan_ = ports_.lidar.connected() && (cycle_ - 1) % static_cast<std::uint64_t>(lidar_every_) == 0;
  if (have_scan_) {
    lidar_.scan(t_release_ns, p_W, yaw, scan_);
    scan_.header.seq = seq_;
    // lidar_dropout: the scan is taken (the noise stream stays that of a flight without it), not sent.
    if (!faults_.empty() && faults_.lidarDropped()) have_scan_ = false;
  }
  sampleCamera(t_release_ns, p_W, yaw);
  landmarks_.reset();
  if (landmark_camera_ && t_release_ns >= next_landmarks_ns_) {
    landmark_camera_->observe(t_release_ns, p_W, yaw, landmark_frame_);
    estimation::FeatureFrame observed = estimation::toFeatureFrame(landmark_frame_);
    if (!faults_.empty() && faults_.cameraBlack()) observed.features.clear();  // the same camera, blacked out
    landmarks_ = std::make_shared<const estimation::FeatureFrame>(std::move(observed));
    // The next frame time after this release: frames missed in a stall are not made up.
    while (next_landmarks_ns_ <= t_release_ns) next_landmarks_ns_ += frame_period_ns_;
  }

  if (o_.world->collides(p_W, o_.airframe.collision_radius_m)) {
    collision_p_W_ = p_W;
    finishFlight(Outcome::kCollided, t_release_ns, "vehicle sphere touched a wall, the floor or the ceiling");
  } else if ((p_W - o_.goal_W).norm() <= o_.goal_tolerance_m) {
    finishFlight(Outcome::kReached, t_release_ns, "within the goal tolerance");
  } else if (t_release_ns >= time_limit_ns_) {
    finishFlight(Outcome::kTimeout, t_release_ns, "mission time limit reached");
  } else if (!x_.allFinite()) {
    finishFlight(Outcome::kAborted, t_release_ns, "simulation state became non-finite");
  }
}

void SimTask::commit(core::TimeNs t_visible_ns) {
  truth_.header.t_publish_ns = t_visible_ns;
  ports_.truth_to_estimation.write(truth_);
  (void)ports_.truth_log.tryPush(truth_);
  if (have_imu_) {
    imu_sample_.header.t_publish_ns = t_visible_ns;
    (void)ports_.imu.tryPush(imu_sample_);
    have_imu_ = false;
  }
  if (have_scan_) {
    scan_.header.t_publish_ns = t_visible_ns;
    (void)ports_.lidar.tryPush(scan_);
    have_scan_ = false;
  }
  auto send = [this](const FramePtr& f) {
    if (ports_.frames_to_mapping.connected()) (void)ports_.frames_to_mapping.tryPush(f);
    if (ports_.frames_to_estimation.connected()) (void)ports_.frames_to_estimation.tryPush(f);
    if (ports_.camera.connected()) ports_.camera.write(f);
  };
  for (const FramePtr& f : late_frames_) send(f);  // sampled earlier: they go first
  late_frames_.clear();
  if (frame_) {
    send(frame_);
    frame_.reset();
  }
  if (landmarks_) {
    (void)ports_.landmarks.tryPush(std::move(landmarks_));
    landmarks_.reset();
  }
}

void SimTask::sampleCamera(core::TimeNs t_release_ns, const Eigen::Vector3d& p_W, double yaw) {
  frame_.reset();
  if (!faults_.empty()) {
    const auto& due = faults_.dueFrames(t_release_ns);
    late_frames_.assign(due.begin(), due.end());
  }
  if (!camera_ || t_release_ns < next_frame_ns_) return;
  frame_ = camera_->render(t_release_ns, p_W, yaw);
  // The next frame time after this release: frames missed in a stall are not made up.
  while (next_frame_ns_ <= t_release_ns) next_frame_ns_ += frame_period_ns_;
  if (faults_.empty()) return;
  // Rendered either way, so the pixel noise stream stays that of a flight without the fault.
  if (faults_.cameraBlack()) frame_ = SimFaults::blackFrame(*frame_);
  if (const core::TimeNs delay_ns = faults_.frameDelayNs(); delay_ns > 0) {
    faults_.holdFrame(std::move(frame_), t_release_ns + delay_ns);
    frame_.reset();
  }
}

void SimTask::reportFault(const core::FaultSpec& f, core::FaultPhase phase, core::TimeNs t_ns) {
  emitFaultEvent(ports_.events, f, phase, t_ns, "sim", cycle_);
}

void SimTask::finish() {
  if (!faults_.empty()) faults_.endAll(std::max<core::TimeNs>(t_last_ns_, 0), report_);
}

void SimTask::finishFlight(Outcome o, core::TimeNs t_ns, std::string_view detail) {
  outcome_.store(o, std::memory_order_release);
  const auto kind = o == Outcome::kReached    ? core::EventKind::kGoalReached
                    : o == Outcome::kCollided ? core::EventKind::kCollision
                    : o == Outcome::kTimeout  ? core::EventKind::kTimeout
                                              : core::EventKind::kInfo;
  const double dist = (x_.segment<3>(core::sx::kPos) - o_.goal_W).norm();
  emitEvent(ports_.events, kind, t_ns, "sim", detail, dist, cycle_);
  request_stop_();
}

}  // namespace aerobat::apps
