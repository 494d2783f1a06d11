#include "aerobat/apps/sim_task.hpp"

#include <cmath>

#include "aerobat/model/integrator.hpp"

namespace aerobat::apps {

const char* outcomeName(Outcome o) noexcept {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kReached: return "reached";
    case Outcome::kCollided: return "collided";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kAborted: return "aborted";
  }
  return "unknown";
}

core::StateVector initialState(const Mission& mission) {
  core::StateVector x = mission.trim.stateAt(mission.start.position_W, mission.start.yaw_rad);
  core::Rng rng = core::Rng::stream(mission.seed, "initial_state");
  const double dp = mission.perturbation.position_m, da = mission.perturbation.orientation_rad;
  for (int i = 0; i < 3; ++i) x[core::sx::kPos + i] += rng.uniform(-dp, dp);
  for (int i = 0; i < 3; ++i) x[core::sx::kEuler + i] += rng.uniform(-da, da);
  return x;
}

namespace {
int everyNth(double sim_hz, double sensor_hz) {
  return std::max(1, static_cast<int>(std::lround(sim_hz / sensor_hz)));
}
}  // namespace

SimTask::SimTask(const Mission& mission, Channels& channels, std::function<void()> request_stop)
    : middleware::Task(mission.task("sim")),
      mission_(mission),
      ch_(channels),
      request_stop_(std::move(request_stop)),
      dynamics_(mission.airframe),
      imu_(mission.imu, mission.seed),
      lidar_(*mission.world, mission.lidar, mission.seed),
      x_(initialState(mission)),
      u_(mission.trim.u) {
  // Only produce what some consumer reads: sensors for a known map and true state are idle.
  want_lidar_ = mission.map == "observed" && mission.sensor == "lidar";
  frames_to_mapping_ = mission.map == "observed" && mission.sensor == "stereo";
  frames_to_estimation_ = mission.estimator == "ukf";
  want_frames_ = frames_to_mapping_ || frames_to_estimation_;
  if (want_frames_) {
    camera_ = std::make_unique<sim::StereoCamera>(*mission.world, mission.camera, mission.seed);
  }
  const double sim_hz = config().rateHz();
  imu_every_ = everyNth(sim_hz, mission.imu.rate_hz);
  lidar_every_ = everyNth(sim_hz, mission.lidar.rate_hz);
  frame_period_ns_ = core::periodFromRateHz(mission.camera.rate_hz);
  time_limit_ns_ = core::secondsToNs(mission.time_limit_s);
}

void SimTask::step(core::TimeNs t_release_ns) {
  if (outcome_.load(std::memory_order_relaxed) != Outcome::kRunning) return;
  if (t_last_ns_ >= 0) {
    const double dt = core::nsToSeconds(t_release_ns - t_last_ns_);
    // The command that was visible over the last interval (zero-order hold).
    const auto cmd = ch_.command.read();
    if (cmd.generation > 0) u_ = model::clampInput(mission_.airframe, cmd.value.u);
    x_ = model::rk4Step(dynamics_, x_, u_, dt, mission_.sim_substeps);
  }
  t_last_ns_ = t_release_ns;
  ++cycle_;

  const Eigen::Vector3d p_W = x_.segment<3>(core::sx::kPos);
  const double clearance = std::min({mission_.world->signedDistance(p_W.x(), p_W.y()), p_W.z(),
                                     mission_.world->wallHeight() - p_W.z()});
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
  have_scan_ = want_lidar_ && (cycle_ - 1) % static_cast<std::uint64_t>(lidar_every_) == 0;
  if (have_scan_) {
    lidar_.scan(t_release_ns, p_W, yaw, scan_);
    scan_.header.seq = seq_;
  }
  frame_.reset();
  if (want_frames_ && t_release_ns >= next_frame_ns_) {
    frame_ = camera_->render(t_release_ns, p_W, yaw);
    next_frame_ns_ += frame_period_ns_;
  }

  if (mission_.world->collides(p_W, mission_.airframe.collision_radius_m)) {
    collision_p_W_ = p_W;
    finishFlight(Outcome::kCollided, t_release_ns, "vehicle sphere touched a wall, the floor or the ceiling");
  } else if ((p_W - mission_.goal.position_W).norm() <= mission_.goal.tolerance_m) {
    finishFlight(Outcome::kReached, t_release_ns, "within the goal tolerance");
  } else if (t_release_ns >= time_limit_ns_) {
    finishFlight(Outcome::kTimeout, t_release_ns, "mission time limit reached");
  } else if (!x_.allFinite()) {
    finishFlight(Outcome::kAborted, t_release_ns, "simulation state became non-finite");
  }
}

void SimTask::commit(core::TimeNs t_visible_ns) {
  truth_.header.t_publish_ns = t_visible_ns;
  ch_.truth_to_estimation.write(truth_);
  (void)ch_.truth_log.tryPush(truth_);
  if (have_imu_) {
    imu_sample_.header.t_publish_ns = t_visible_ns;
    (void)ch_.imu.tryPush(imu_sample_);
    have_imu_ = false;
  }
  if (have_scan_) {
    scan_.header.t_publish_ns = t_visible_ns;
    (void)ch_.lidar.tryPush(scan_);
    have_scan_ = false;
  }
  if (frame_) {
    if (frames_to_mapping_) (void)ch_.frames_to_mapping.tryPush(frame_);
    if (frames_to_estimation_) (void)ch_.frames_to_estimation.tryPush(frame_);
    frame_.reset();
  }
}

void SimTask::finishFlight(Outcome o, core::TimeNs t_ns, std::string_view detail) {
  outcome_.store(o, std::memory_order_release);
  const auto kind = o == Outcome::kReached    ? core::EventKind::kGoalReached
                    : o == Outcome::kCollided ? core::EventKind::kCollision
                    : o == Outcome::kTimeout  ? core::EventKind::kTimeout
                                              : core::EventKind::kInfo;
  const double dist = (x_.segment<3>(core::sx::kPos) - mission_.goal.position_W).norm();
  emitEvent(ch_.sim_events, kind, t_ns, "sim", detail, dist, cycle_);
  request_stop_();
}

}  // namespace aerobat::apps
