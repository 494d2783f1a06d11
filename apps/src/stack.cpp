#include "aerobat/apps/stack.hpp"

#include <cmath>

#include "aerobat/apps/sim_true_world.hpp"
#include "aerobat/core/random.hpp"
#include "aerobat/model/linearization.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/worlds/turn_radius.hpp"

namespace aerobat::apps {

using core::EstimatorKind;
using core::MapMode;
using core::SensorKind;

core::StateVector initialState(const Mission& mission) {
  core::StateVector x = mission.trim.stateAt(mission.start.position_W, mission.start.yaw_rad);
  core::Rng rng = core::Rng::stream(mission.seed, "initial_state");
  const double dp = mission.perturbation.position_m, da = mission.perturbation.orientation_rad;
  for (int i = 0; i < 3; ++i) x[core::sx::kPos + i] += rng.uniform(-dp, dp);
  for (int i = 0; i < 3; ++i) x[core::sx::kEuler + i] += rng.uniform(-da, da);
  return x;
}

MapPtr knownMapSnapshot(const sim::World& world) {
  auto grid = mapping::OccupancyGrid2D::fromOccupancy(world.width(), world.height(), world.resolution(),
                                                      world.origin(), world.occupancy());
  return mapping::MapSnapshot::build(std::move(grid), mapping::UnknownPolicy::kOccupied, 0, 1);
}

control::LevelFlightHold levelFlightHold(const Mission& m) {
  const model::FixedWingDynamics dynamics(m.airframe);
  control::StateMatrix A;
  control::InputMatrix B;
  core::StateVector f;
  model::linearize(dynamics, m.trim.x, m.trim.u, A, B, &f);
  // The turning holds' yaw rate bound: trim speed over the sustained-turn radius there.
  double max_turn_rate = 0.0;
  if ((m.hold_turn_s > 0.0 || m.nmpc.exit.clear_m > 0.0) && m.trim.success) {
    const double v = m.trim.x.segment<3>(core::sx::kVel).norm();
    try {
      max_turn_rate = v / worlds::minTurnRadius(m.airframe, v).radius_m;
    } catch (const core::ConfigError&) {
      max_turn_rate = 0.0;  // the airframe cannot turn level at trim speed: the hold flies level
    }
  }
  return control::LevelFlightHold({.x_trim = m.trim.x,
                                   .u_trim = m.trim.u,
                                   .trim_ok = m.trim.success,
                                   .Q_diag = m.nmpc.tvlqr.Q_diag,
                                   .R_diag = m.nmpc.tvlqr.R_diag,
                                   .limits = m.input_limits,
                                   .turn_s = m.hold_turn_s,
                                   .max_turn_rate = max_turn_rate},
                                  A, B, f);
}

std::vector<middleware::Task*> Stack::tasks() const {
  return {sim.get(), estimation.get(), mapping.get(), planning.get(), control.get(), monitor.get(), telemetry.get()};
}

SimTask::Options simOptions(const Mission& m) {
  return {.world = m.world,
          .airframe = m.airframe,
          .x0 = initialState(m),
          .u_trim = m.trim.u,
          .goal_W = m.goal.position_W,
          .goal_tolerance_m = m.goal.tolerance_m,
          .time_limit_s = m.time_limit_s,
          .substeps = m.sim_substeps,
          .imu = m.imu,
          .lidar = m.lidar,
          .camera = m.camera,
          .seed = m.seed,
          .faults = m.faults};
}

namespace {

// Each task's options: the slice of the mission it needs, nothing more.

MappingTask::Options mappingOptions(const Mission& m, mapping::FieldBuild snapshot_field) {
  MappingTask::Options o;
  o.snapshot_field = snapshot_field;
  o.map = m.map;
  o.sensor = m.sensor;
  o.mapping = m.mapping;
  if (m.map == MapMode::kKnown) {
    o.known_map = knownMapSnapshot(*m.world);
    return o;
  }
  // The observed map is sliced into a grid over the world's bounds at the OctoMap resolution.
  const double res = m.mapping.octomap.resolution_m;
  const Eigen::Vector2d extent = m.world->boundsMax() - m.world->boundsMin();
  o.slice.width = static_cast<int>(std::ceil(extent.x() / res - 1e-9));
  o.slice.height = static_cast<int>(std::ceil(extent.y() / res - 1e-9));
  o.slice.origin_W = m.world->boundsMin();
  o.max_updates = static_cast<std::size_t>((m.time_limit_s + 2.0) * m.task("mapping").rateHz()) + 16;
  return o;
}

PlanningTask::Options planningOptions(const Mission& m, const core::WallClock* budget_clock, bool record_problems) {
  PlanningTask::Options o{.airframe = m.airframe,
                          .nmpc = m.nmpc,
                          .seed = m.seed,
                          .goal_W = m.goal.position_W,
                          .prediction_s = m.prediction_s,
                          .observed_map = m.map == core::MapMode::kObserved,
                          .true_world = nullptr,
                          .predictor = nullptr,
                          .budget_clock = budget_clock,
                          .u_trim = m.trim.u,
                          .input_limits = m.input_limits,
                          .control_period_s = 1.0 / m.task("control").rateHz(),
                          .record_problems = record_problems,
                          .faults = m.faults};
  if (m.prediction_s > 0.0) {
    // Perfect map prediction simulates the sensor against the true world (thesis §6.4.2): the
    // one way the true world reaches an algorithm module, through the app's view of the sim.
    const bool stereo = m.sensor == SensorKind::kStereo;
    const auto sensor = stereo ? mapping::PredictionSensor::kStereo : mapping::PredictionSensor::kLidar;
    o.true_world = std::make_unique<SimTrueWorld>(*m.world, m.lidar);
    o.predictor = std::make_unique<mapping::MapPredictor>(
        *o.true_world,
        m.mapping.predictorOptions(sensor, stereo ? m.camera.rate_hz : m.lidar.rate_hz, m.camera.geometry));
  }
  return o;
}

ControlTask::Options controlOptions(const Mission& m) {
  // The hold's gain, once, before any thread starts (the CARE solve takes milliseconds).
  return {.input_limits = m.input_limits,
          .hold = std::make_shared<const control::LevelFlightHold>(levelFlightHold(m))};
}

TelemetryTask::Options telemetryOptions(const Mission& m, bool quiet, bool dds_camera, bool log_camera) {
  return {.goal_W = m.goal.position_W,
          .task_stats_hz = m.dds.task_stats_hz,
          .map_hz = m.dds.map_hz,
          .camera_hz = m.dds.camera_hz,
          .dds_camera = dds_camera,
          .log_camera_hz = log_camera ? m.flight_log.camera_hz : 0.0,
          .reserve_samples = static_cast<std::size_t>(m.time_limit_s * m.task("sim").rateHz()) + 16,
          .quiet = quiet};
}

}  // namespace

std::unique_ptr<Stack> buildStack(const Mission& m, StackEnv env) {
  auto s = std::make_unique<Stack>();
  Channels& ch = *s->channels;
  Wiring& w = s->wiring;
  for (const auto& name : kTaskNames) w.task(m.task(name));

  // Which data flows this mission has (the ports left unconnected are not produced).
  const bool observed = m.map == MapMode::kObserved;
  const bool lidar_map = observed && m.sensor == SensorKind::kLidar;
  const bool stereo_map = observed && m.sensor == SensorKind::kStereo;
  const bool ukf = m.estimator == EstimatorKind::kUkf;
  // The visibility cost's features: S-UKF-LG's front end, else the landmark camera.
  // Recorded problems carry the features too, so they replay with and without the cost.
  const bool features = m.nmpc.transcription.visibility.enabled ||
                          (env.record_problems && (ukf || !m.world->landmarks().empty()));
  const bool landmarks = features && !ukf;
  // The left camera for aerobat/camera/left (when DDS runs) and for flight.mcap (when the run
  // records): only frames rendered for a consumer anyway.
  const bool dds_camera = m.dds.camera && env.dds != nullptr && (ukf || stereo_map);
  const bool log_camera =
      env.recorder != nullptr && m.flight_log.mcap && m.flight_log.camera_hz > 0.0 && (ukf || stereo_map);
  const bool camera = dds_camera || log_camera;
  using FrameWriter = middleware::QueueWriter<FramePtr, 8>;
  using FrameReader = middleware::QueueReader<FramePtr, 8>;
  using ScanWriter = middleware::QueueWriter<core::LidarScan, 64>;
  using ScanReader = middleware::QueueReader<core::LidarScan, 64>;
  using LandmarksWriter = middleware::QueueWriter<FeatureFramePtr, 8>;
  using LandmarksReader = middleware::QueueReader<FeatureFramePtr, 8>;
  using FeatureMapWriter = middleware::MailboxWriter<FeatureMapPtr>;
  using FeatureMapReader = middleware::MailboxReader<FeatureMapPtr>;

  s->sim = std::make_unique<SimTask>(
      m.task("sim"), simOptions(m),
      SimTask::Ports{
          .command = w.reader(ch.command, "sim"),
          .truth_to_estimation = w.writer(ch.truth_to_estimation, "sim"),
          .truth_log = w.writer(ch.truth_log, "sim"),
          .imu = w.writer(ch.imu, "sim"),
          .lidar = lidar_map ? w.writer(ch.lidar, "sim") : ScanWriter{},
          .frames_to_estimation = ukf ? w.writer(ch.frames_to_estimation, "sim") : FrameWriter{},
          .frames_to_mapping = stereo_map ? w.writer(ch.frames_to_mapping, "sim") : FrameWriter{},
          .landmarks = landmarks ? w.writer(ch.landmarks, "sim") : LandmarksWriter{},
          .camera = camera ? w.writer(ch.camera_to_telemetry, "sim") : middleware::MailboxWriter<FramePtr>{},
          .events = w.writer(ch.sim_events, "sim"),
      },
      std::move(env.request_stop));

  s->estimation = std::make_unique<EstimationTask>(
      m.task("estimation"),
      EstimationTask::Options{.estimator = m.estimator,
                              .ukf = m.estimation,
                              .theta_max_rad = m.nmpc.transcription.visibility.theta_max_rad,
                              .feature_window_s = m.nmpc.transcription.visibility.window_s,
                              .max_features = m.nmpc.transcription.visibility.max_features},
      EstimationTask::Ports{
          .truth = w.reader(ch.truth_to_estimation, "estimation"),
          .imu = w.reader(ch.imu, "estimation"),
          .frames = ukf ? w.reader(ch.frames_to_estimation, "estimation") : FrameReader{},
          .landmarks = landmarks ? w.reader(ch.landmarks, "estimation") : LandmarksReader{},
          .features = features ? w.writer(ch.features_to_planning, "estimation") : FeatureMapWriter{},
          .to_control = w.writer(ch.estimate_to_control, "estimation"),
          .to_planning = w.writer(ch.estimate_to_planning, "estimation"),
          .to_mapping = w.writer(ch.estimate_to_mapping, "estimation"),
          .log = w.writer(ch.estimate_log, "estimation"),
          .events = w.writer(ch.estimation_events, "estimation"),
      });

  s->mapping = std::make_unique<MappingTask>(
      m.task("mapping"), mappingOptions(m, env.snapshot_field),
      MappingTask::Ports{
          .estimate = w.reader(ch.estimate_to_mapping, "mapping"),
          .lidar = lidar_map ? w.reader(ch.lidar, "mapping") : ScanReader{},
          .frames = stereo_map ? w.reader(ch.frames_to_mapping, "mapping") : FrameReader{},
          .to_planning = w.writer(ch.map_to_planning, "mapping"),
          .to_telemetry = w.writer(ch.map_to_telemetry, "mapping"),
      });

  s->planning = std::make_unique<PlanningTask>(m.task("planning"), planningOptions(m, env.planning_budget, env.record_problems),
                                               PlanningTask::Ports{
                                                   .map = w.reader(ch.map_to_planning, "planning"),
                                                   .estimate = w.reader(ch.estimate_to_planning, "planning"),
                                                   .features = features
                                                                   ? w.reader(ch.features_to_planning, "planning")
                                                                   : FeatureMapReader{},
                                                   .policy = w.writer(ch.policy, "planning"),
                                                   .log = w.writer(ch.plan_log, "planning"),
                                                   .events = w.writer(ch.planning_events, "planning"),
                                               });

  s->control = std::make_unique<ControlTask>(m.task("control"), controlOptions(m),
                                             ControlTask::Ports{
                                                 .estimate = w.reader(ch.estimate_to_control, "control"),
                                                 .policy = w.reader(ch.policy, "control"),
                                                 .command = w.writer(ch.command, "control"),
                                                 .log = w.writer(ch.command_log, "control"),
                                                 .events = w.writer(ch.control_events, "control"),
                                             });

  // The monitor reads the executor's statistics, not a channel; its events go to telemetry.
  s->monitor = std::make_unique<middleware::DeadlineMonitor>(env.executor, m.task("monitor"));

  s->telemetry = std::make_unique<TelemetryTask>(
      m.task("telemetry"), telemetryOptions(m, env.quiet, dds_camera, log_camera),
      TelemetryTask::Ports{
          .truth_log = w.reader(ch.truth_log, "telemetry"),
          .estimate_log = w.reader(ch.estimate_log, "telemetry"),
          .command_log = w.reader(ch.command_log, "telemetry"),
          .plan_log = w.reader(ch.plan_log, "telemetry"),
          .map = w.reader(ch.map_to_telemetry, "telemetry"),
          .camera = camera ? w.reader(ch.camera_to_telemetry, "telemetry") : middleware::MailboxReader<FramePtr>{},
          .sim_events = w.reader(ch.sim_events, "telemetry"),
          .estimation_events = w.reader(ch.estimation_events, "telemetry"),
          .planning_events = w.reader(ch.planning_events, "telemetry"),
          .control_events = w.reader(ch.control_events, "telemetry"),
          .monitor_events = w.reader(s->monitor->events(), {"monitor_events", "Event"}, "monitor", "telemetry"),
      },
      env.executor, std::move(env.dds), env.recorder);
  return s;
}

}  // namespace aerobat::apps
