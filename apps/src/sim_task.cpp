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
      x_(o_.x0),
      u_(o_.u_trim) {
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

void SimTask::step(core::TimeNs t_release_ns) {
  if (outcome_.load(std::memory_order_relaxed) != Outcome::kRunning) return;
  if (t_last_ns_ >= 0) {
    const double dt = core::nsToSeconds(t_release_ns - t_last_ns_);
    // The command that was visible over the last interval (zero-order hold).
    const auto cmd = ports_.command.read();
    if (cmd.generation > 0) u_ = model::clampInput(o_.airframe, cmd.value.u);
    x_ = model::rk4Step(dynamics_, x_, u_, dt, o_.substeps);
  }
  t_last_ns_ = t_release_ns;
  ++cycle_;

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
  }
  const double yaw = x_[core::sx::kEuler + 2];
  have_scan_ = ports_.lidar.connected() && (cycle_ - 1) % static_cast<std::uint64_t>(lidar_every_) == 0;
  if (have_scan_) {
    lidar_.scan(t_release_ns, p_W, yaw, scan_);
    scan_.header.seq = seq_;
  }
  frame_.reset();
  if (camera_ && t_release_ns >= next_frame_ns_) {
    frame_ = camera_->render(t_release_ns, p_W, yaw);
    next_frame_ns_ += frame_period_ns_;
  }
  landmarks_.reset();
  if (landmark_camera_ && t_release_ns >= next_landmarks_ns_) {
    landmark_camera_->observe(t_release_ns, p_W, yaw, landmark_frame_);
    landmarks_ = std::make_shared<const estimation::FeatureFrame>(estimation::toFeatureFrame(landmark_frame_));
    next_landmarks_ns_ += frame_period_ns_;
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
  if (frame_) {
    if (ports_.frames_to_mapping.connected()) (void)ports_.frames_to_mapping.tryPush(frame_);
    if (ports_.frames_to_estimation.connected()) (void)ports_.frames_to_estimation.tryPush(frame_);
    frame_.reset();
  }
  if (landmarks_) {
    (void)ports_.landmarks.tryPush(std::move(landmarks_));
    landmarks_.reset();
  }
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
