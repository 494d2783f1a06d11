#include "aerobat/apps/mission.hpp"

#include <sstream>

#include "aerobat/core/config.hpp"
#include "aerobat/dds/participant.hpp"

namespace aerobat::apps {

using core::ConfigError;
using core::ConfigNode;

namespace {
/// Default estimation deadline for `estimator: ukf`, ms (see defaultTaskConfig).
constexpr double kUkfEstimationDeadlineMs = 10.0;
constexpr int kEstimationCpu = 1;
}  // namespace

middleware::TaskConfig defaultTaskConfig(const std::string& name, const std::string& estimator) {
  // Placement on 2 cores: CPU 0 runs the sim and control at 100 Hz; CPU 1 estimation and the
  // heavy, slower work (mapping, planning). Monitor and telemetry float. Priorities only take
  // effect where SCHED_FIFO is permitted. Control outranks the sim: the sim stands in for the
  // physical world and renders stereo frames for 3-6 ms inside its cycle, which at a lower
  // control priority delayed control past its 5 ms deadline in 28-31 % of ukf cycles. Running
  // first at a shared release, control uses the previous cycle's estimate -- as in lockstep,
  // where the estimate becomes visible at release + its deadline.
  using middleware::TaskConfig;
  if (name == "sim") return TaskConfig::make(name, 100.0, 10.0, 90, 0);
  if (name == "estimation") {
    // S-UKF-LG runs its image front end and MSCKF update in the cycle a frame arrives (every
    // third or fourth cycle, 4-6 ms; README, estimation). Deadline = the period: control, its
    // first reader, releases one period later anyway. CPU 1 for every estimator: on CPU 0 it
    // waits behind the sim's stereo render (prio 90, up to 11 ms): the ukf overran its period,
    // and even the microsecond baselines missed their 5 ms deadline in 17-314 of ~1260 cycles of
    // a real-time stereo flight (1 with CPU 1). On CPU 1 it only preempts planning and mapping.
    return TaskConfig::make(name, 100.0, estimator == "ukf" ? kUkfEstimationDeadlineMs : 5.0, 70, kEstimationCpu);
  }
  if (name == "mapping") return TaskConfig::make(name, 20.0, 50.0, 50, 1);
  if (name == "planning") return TaskConfig::make(name, 5.0, 200.0, 40, 1);
  if (name == "control") return TaskConfig::make(name, 100.0, 5.0, 95, 0);
  if (name == "monitor") return TaskConfig::make(name, 10.0, 100.0, 30, -1);
  if (name == "telemetry") return TaskConfig::make(name, 20.0, 50.0, 0, -1);
  throw ConfigError("unknown task '" + name + "'");
}

namespace {

void readTasks(const ConfigNode& root, Mission& m) {
  const ConfigNode tasks = root.child("tasks");
  for (const auto& name : kTaskNames) {
    m.tasks.emplace(name, middleware::TaskConfig::fromConfig(tasks, name, defaultTaskConfig(name, m.estimator)));
  }
}

void checkRates(const ConfigNode& root, const Mission& m) {
  const double sim_hz = m.task("sim").rateHz();
  auto divides = [&](double rate_hz, const std::string& key) {
    const double ratio = sim_hz / rate_hz;
    if (rate_hz > sim_hz || std::abs(ratio - std::round(ratio)) > 1e-6) {
      std::ostringstream os;
      os << "value " << rate_hz << " Hz must divide the sim rate " << sim_hz << " Hz";
      root.fail(key, os.str());
    }
  };
  divides(m.imu.rate_hz, "sensors.imu.rate_hz");
  divides(m.lidar.rate_hz, "sensors.lidar.rate_hz");
  // 30 Hz does not divide 100 Hz: the camera fires on the sim step nearest each frame time.
  if (m.camera.rate_hz > sim_hz) root.fail("sensors.camera.rate_hz", "must not exceed the sim rate");
}

/// mapping: block and planner.prediction_s (thesis §6.2–6.4).
void readMapping(const ConfigNode& root, Mission& m) {
  m.mapping = mapping::MappingOptions::fromConfig(root.child("mapping"));
  m.nmpc.frontier.search = m.mapping.frontier;
  const ConfigNode planner = root.child("planner");
  m.nmpc.frontier.max_horizon_s = planner.getNumber("frontier_max_horizon_s", 1.5, 0.0, 10.0);
  // 1.2 s, not 0.8 s: LIDAR's 60 deg fan sees the side of a corner only once in it, and at 0.8 s
  // it reached u_turn's second corner and zigzag's first too fast to turn (seeds 1-50: 44/50
  // and 43/50; 47/50 and 47/50 at 1.2 s; README, mapping).
  m.nmpc.frontier.approach_time_s = planner.getNumber("frontier_approach_time_s", 1.2, 0.0, 10.0);
  m.nmpc.frontier.intersection_clearance_m = planner.getNumber("frontier_intersection_clearance_m", 1.0, 0.0, 10.0);
  const bool frontier_prediction = m.nmpc.geometry.horizon.method == planning::HorizonMethod::kFrontierPrediction;
  m.prediction_s = planner.getNumber("prediction_s", frontier_prediction ? 0.1 : 0.0, 0.0, 2.0);
  // Unknown space counts as free for the RRT: a single tree picks its exit from the known
  // pocket at random, and the fast path then keeps it (NmpcPlanner, best of N). For an
  // observed map the planner regrows the RRT every cycle as the thesis does, best of 8 with
  // unknown stretches weighted 2x, unless the mission says otherwise. Every horizon method
  // gets the same planner.
  if (m.map == "observed") {
    if (!planner.has("rrt_attempts")) m.nmpc.rrt_attempts = 8;
    if (!planner.has("rrt_unknown_weight")) m.nmpc.rrt_unknown_weight = 2.0;
    if (!planner.has("reuse_rrt_path")) m.nmpc.reuse_rrt_path = false;
    // A map that grows moves the horizon by metres between cycles, so cold starts are common:
    // they take 40–55 LM iterations (measured on stereo hallway launches), more than the 4 × 15
    // a known map needs. Every horizon method gets the same budget; planner.max_iterations: 15
    // is the thesis-like cap (README, Table 6.1).
    if (!planner.has("max_iterations")) m.nmpc.transcription.max_iterations = 32;
    // Stereo: cold starts from the RRT guide, not warm starts from the previous plan. Its map
    // reaches 5 m ahead, so the horizon jumps as walls come into view, and a seed that aims
    // at the last horizon kept the solver off for 132 iterations while the vehicle flew on
    // into a wall (thesis ch. 1 names this risk of warm starts in unknown space). LIDAR sees
    // 10 m ahead in a 60 deg fan: its horizon moves smoothly, and round a corner whose side it
    // has not seen the guide is a poorer seed than the turn already planned. Lockstep, seeds
    // 1-10, both frontier methods (README, mapping): stereo on 5 worlds 84/100 warm, 100/100
    // cold; LIDAR on hallway, u_turn and zigzag 59/60 warm, 46/60 cold (zigzag 10/20). Known
    // maps keep warm starts.
    if (!planner.has("warm_start")) m.nmpc.transcription.warm_start = m.sensor != "stereo";
  }
  // A known map has no unknown cells: the known-space field would equal the map's own.
  if (m.map != "observed") m.nmpc.known_space = false;
  if (m.prediction_s > 0.0 && m.map != "observed") {
    planner.fail("prediction_s", "map prediction needs map: observed (got map: " + m.map + ")");
  }
}

}  // namespace

Mission loadMission(const std::filesystem::path& path, const std::vector<std::string>& sets,
                    std::optional<unsigned long> seed_override) {
  ConfigNode root = ConfigNode::loadFile(path);
  for (const auto& s : sets) root.applyOverride(s);

  Mission m;
  m.file = path;
  m.name = root.get<std::string>("name", path.stem().string());
  m.seed = static_cast<unsigned long>(root.getInt("seed", 1, 0, 2'000'000'000));
  if (seed_override) m.seed = *seed_override;
  m.world_path = root.getPath("world", "");
  if (m.world_path.empty()) root.fail("world", "missing required key (a world YAML file)");
  m.airframe_path = root.getPath("airframe", "");
  if (m.airframe_path.empty()) root.fail("airframe", "missing required key (an airframe YAML file)");

  const ConfigNode start = root.child("start");
  m.start.position_W = start.getVec3("position", m.start.position_W);
  m.start.yaw_rad = start.getNumber("yaw", 0.0, -7.0, 7.0);
  m.start.speed_mps = start.getNumber("speed", m.start.speed_mps, 1.0, 30.0);
  const ConfigNode goal = root.child("goal");
  if (!goal.has("position")) goal.fail("position", "missing required key");
  m.goal.position_W = goal.getVec3("position", Eigen::Vector3d::Zero());
  m.goal.tolerance_m = goal.getNumber("tolerance_m", 0.5, 0.01, 100.0);
  const ConfigNode pert = root.child("initial_perturbation");
  m.perturbation.position_m = pert.getNumber("position_m", 0.2, 0.0, 5.0);
  m.perturbation.orientation_rad = pert.getNumber("orientation_rad", 0.1, 0.0, 1.0);
  m.time_limit_s = root.getNumber("time_limit_s", 60.0, 0.1, 3600.0);
  m.sensor = root.getEnum("sensor", "lidar", {"lidar", "stereo"});
  m.map = root.getEnum("map", "known", {"known", "observed"});
  m.estimator = root.getEnum("estimator", "truth", {"truth", "imu", "ukf"});
  m.sim_substeps = static_cast<int>(root.child("sim").getInt("substeps", 4, 1, 100));

  const ConfigNode sensors = root.child("sensors");
  m.imu = sim::ImuOptions::fromConfig(sensors.child("imu"));
  m.lidar = sim::LidarOptions::fromConfig(sensors.child("lidar"));
  m.camera = sim::CameraOptions::fromConfig(sensors.child("camera"));
  m.nmpc = planning::NmpcOptions::fromConfig(root.child("planner"), root.child("control"));
  readMapping(root, m);
  m.estimation = estimation::EstimatorOptions::fromConfig(root.child("estimation"));
  const ConfigNode dds = root.child("dds");
  m.dds.enabled = dds.get<bool>("enabled", true);
  m.dds.domain = static_cast<int>(dds.getInt("domain", 0, 0, 232));
  m.dds.interface = dds.get<std::string>("interface", "lo");
  if (!aerobat::dds::isValidInterfaceName(m.dds.interface)) {
    dds.fail("interface", "'" + m.dds.interface + "' is not an interface name or address (1-64 of [A-Za-z0-9._:-], e.g. lo)");
  }
  m.dds.task_stats_hz = dds.getNumber("task_stats_hz", 2.0, 0.1, 100.0);
  m.dds.map_hz = dds.getNumber("map_hz", 1.0, 0.1, 100.0);
  readTasks(root, m);
  // Aliases the thesis' vocabulary uses: planner.rate_hz and control.rate_hz set the task rates.
  for (const auto& [block, task] : {std::pair{"planner", "planning"}, std::pair{"control", "control"}}) {
    const ConfigNode b = root.child(block);
    if (b.has("rate_hz")) {
      auto& cfg = m.tasks.at(task);
      const double hz = b.getNumber("rate_hz", cfg.rateHz(), 0.1, 10'000.0);
      const bool explicit_task = root.child("tasks").child(task).has("rate_hz");
      if (explicit_task && std::abs(hz - cfg.rateHz()) > 1e-9) {
        b.fail("rate_hz", "conflicts with tasks." + std::string(task) + ".rate_hz");
      }
      const double deadline_ms = std::min(cfg.deadlineMs(), 1000.0 / hz);
      cfg = middleware::TaskConfig::make(task, hz, deadline_ms, cfg.priority, cfg.cpu);
    }
  }
  checkRates(root, m);
  m.nmpc.goal_tolerance_m = m.goal.tolerance_m;
  m.nmpc.control_period_s = 1.0 / m.task("control").rateHz();
  // The plan becomes visible at the planning deadline (lockstep) or earlier (real time): start
  // it where the vehicle will be then, unless the mission says otherwise.
  if (!root.child("planner").has("latency_s")) m.nmpc.latency_s = m.task("planning").deadlineMs() / 1000.0;
  // Off by default: over hallway seeds 1-40 with ukf, 0.1 m traded second-corner failures
  // (estimate error) for first-corner ones (a tighter corridor), 37/40 either way (README).
  m.estimation_margin_m = root.child("planner").getNumber("estimation_margin_m", 0.0, 0.0, 2.0);
  root.rejectUnknownKeys();

  // Resolve the files the mission names; their own errors name their own files.
  m.world = std::make_shared<const sim::World>(sim::World::loadFile(m.world_path));
  if (!root.child("planner").has("ceiling_m")) m.nmpc.transcription.ceiling_m = m.world->wallHeight();
  m.airframe = model::loadAirframe(m.airframe_path);
  const auto& lim = m.airframe.limits;
  m.input_limits.u_min << -lim.surface_rate_max_rad_s, lim.throttle_min;
  m.input_limits.u_max << lim.surface_rate_max_rad_s, lim.throttle_max;
  // The estimate's error margin widens both clearance constraints (RRT and transcription).
  if (m.estimation_margin_m > 0.0) {
    auto& r = m.nmpc.transcription.obstacle_radius_m;
    r = (r > 0.0 ? r : m.airframe.collision_radius_m) + m.estimation_margin_m;
    m.nmpc.geometry.rrt.radius_m += m.estimation_margin_m;
  }
  m.trim = model::trimLevelFlight(m.airframe, m.start.speed_mps);
  if (!m.trim.success) {
    start.fail("speed", "no level-flight trim at " + std::to_string(m.start.speed_mps) + " m/s for airframe '" +
                            m.airframe.name + "': " + m.trim.message);
  }
  auto inside = [&](const Eigen::Vector3d& p) {
    return !m.world->collides(p, m.airframe.collision_radius_m);
  };
  if (!inside(m.start.position_W)) start.fail("position", "is inside or too close to a wall, floor or ceiling");
  if (!inside(m.goal.position_W)) goal.fail("position", "is inside or too close to a wall, floor or ceiling");
  return m;
}

std::string Mission::describe() const {
  std::ostringstream os;
  os << "mission " << name << " (" << file.string() << "), seed " << seed << "\n";
  os << "  world " << world_path.string() << ", airframe " << airframe.name << "\n";
  os << "  start [" << start.position_W.transpose() << "] yaw " << start.yaw_rad << " rad at " << start.speed_mps
     << " m/s; goal [" << goal.position_W.transpose() << "] ±" << goal.tolerance_m << " m; limit " << time_limit_s
     << " s\n";
  os << "  sensor " << sensor << ", map " << map << ", estimator " << estimator << "\n";
  os << "  planner horizon " << planning::horizonMethodName(nmpc.geometry.horizon.method) << ", prediction "
     << prediction_s << " s\n";
  if (map == "observed") {
    std::istringstream lines(mapping.describe());
    for (std::string line; std::getline(lines, line);) os << "  " << line << "\n";
  }
  if (estimator == "ukf") os << "  " << estimation.describe() << "\n";
  if (estimation_margin_m > 0.0) {
    os << "  planner clearance +" << estimation_margin_m << " m for the estimate's error (RRT radius "
       << nmpc.geometry.rrt.radius_m << " m, transcription radius " << nmpc.transcription.obstacle_radius_m << " m)\n";
  }
  for (const auto& n : kTaskNames) os << "  task " << tasks.at(n).describe() << "\n";
  return os.str();
}

}  // namespace aerobat::apps
