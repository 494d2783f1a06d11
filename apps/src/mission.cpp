#include "aerobat/apps/mission.hpp"

#include <optional>
#include <sstream>

#include "aerobat/core/config.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/planning/mode_defaults.hpp"

namespace aerobat::apps {

using core::ConfigError;
using core::ConfigNode;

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

/// mapping: block, the frontier horizon keys and planner.prediction_s (thesis §6.2–6.4).
void readMapping(const ConfigNode& root, Mission& m) {
  m.mapping = mapping::MappingOptions::fromConfig(root.child("mapping"));
  m.nmpc.frontier.search = m.mapping.frontier;
  const ConfigNode planner = root.child("planner");
  m.nmpc.frontier.readConfig(planner);
  m.prediction_s =
      planner.getNumber("prediction_s", planning::defaultPredictionS(m.nmpc.geometry.horizon.method), 0.0, 2.0);
  planning::applyModeDefaults(m.nmpc, planner, m.map, m.sensor);
  if (m.prediction_s > 0.0 && m.map != core::MapMode::kObserved) {
    planner.fail("prediction_s", "map prediction needs map: observed (got map: " + std::string(core::name(m.map)) + ")");
  }
}

/// faults: a list of fault strings, or one string of faults joined by ';' (what `--set` and
/// `--vary` pass: a YAML list's commas would split a --vary list), or `none`.
void readFaults(const ConfigNode& root, Mission& m) {
  if (!root.has("faults")) return;
  const YAML::Node node = root.get<YAML::Node>("faults", YAML::Node());
  std::vector<std::string> entries;
  if (node.IsScalar()) {
    std::istringstream is(node.Scalar());
    for (std::string item; std::getline(is, item, ';');) {
      const auto b = item.find_first_not_of(" \t");
      entries.push_back(b == std::string::npos ? "" : item.substr(b, item.find_last_not_of(" \t") - b + 1));
    }
    if (!node.Scalar().empty() && node.Scalar().back() == ';') entries.emplace_back();
    if (entries.size() == 1 && entries[0] == "none") entries.clear();
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!item.IsScalar()) root.fail("faults", "every entry must be a string such as camera_blackout:at=8:for=1");
      entries.push_back(item.Scalar());
    }
  } else if (!node.IsNull()) {
    root.fail("faults", "expected a list of faults, e.g. [\"camera_blackout:at=8:for=1\"] (allowed: " +
                            core::faultGrammars() + ")");
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].empty()) root.fail("faults", "entry " + std::to_string(i + 1) + " is empty");
    try {
      m.faults.push_back(core::parseFault(entries[i]));
    } catch (const ConfigError& e) {
      root.fail("faults", e.what());
    }
    if (core::nsToSeconds(m.faults.back().at_ns) >= m.time_limit_s) {
      std::ostringstream os;
      os << "'" << entries[i] << "': at is not before the mission's time limit (" << m.time_limit_s << " s)";
      root.fail("faults", os.str());
    }
  }
}

/// tags: a list of words (or one word), each [A-Za-z0-9_.-]+.
void readTags(const ConfigNode& root, Mission& m) {
  if (!root.has("tags")) return;
  const YAML::Node node = root.get<YAML::Node>("tags", YAML::Node());
  std::vector<std::string> entries;
  if (node.IsScalar()) {
    entries.push_back(node.Scalar());
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!item.IsScalar()) root.fail("tags", "every entry must be a word such as room or dead_end");
      entries.push_back(item.Scalar());
    }
  } else if (!node.IsNull()) {
    root.fail("tags", "expected a list of words, e.g. [room, dead_end]");
  }
  for (const auto& t : entries) {
    const bool ok = !t.empty() && t.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") ==
                                      std::string::npos;
    if (!ok) root.fail("tags", "'" + t + "' is not a tag (allowed: a non-empty word of letters, digits, _ . -)");
    m.tags.push_back(t);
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
  readTags(root, m);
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
  m.sensor = root.getEnum("sensor", core::SensorKind::kLidar, core::kSensorKindNames);
  m.map = root.getEnum("map", core::MapMode::kKnown, core::kMapModeNames);
  m.estimator = root.getEnum("estimator", core::EstimatorKind::kTruth, core::kEstimatorKindNames);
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
  m.dds.camera = dds.get<bool>("camera", false);
  m.dds.camera_hz = dds.getNumber("camera_hz", 10.0, 0.1, 10.0);
  const ConfigNode flight_log = root.child("flight_log");
  m.flight_log.mcap = flight_log.get<bool>("mcap", true);
  m.flight_log.compression = flight_log.getEnum("compression", "zstd", {"zstd", "lz4", "none"});
  m.flight_log.map_hz = flight_log.getNumber("map_hz", 2.0, 0.1, 100.0);
  m.flight_log.camera_hz = flight_log.getNumber("camera_hz", 2.0, 0.0, 10.0);
  readTasks(root, m);
  readFaults(root, m);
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
  m.estimation_margin_m = root.child("planner").getNumber("estimation_margin_m", 0.0, 0.0, 2.0);
  m.hold_turn_s = root.child("control").getNumber("hold_turn_s", 0.0, 0.0, 5.0);
  // world_texture: the mission's override of the world's wall_texture (keys it leaves out keep
  // the world's values), so `--vary world_texture.patch_fraction=…` sweeps feature scarcity.
  // Its base is the world's own texture, so the world loads first when the key is there.
  std::optional<sim::World> world;
  if (root.has("world_texture")) {
    world.emplace(sim::World::loadFile(m.world_path));
    const sim::WallTextureOptions texture =
        sim::WallTextureOptions::fromConfig(root.child("world_texture"), world->wallTexture());
    world.emplace(world->withWallTexture(texture));
  }
  root.rejectUnknownKeys();

  // Resolve the files the mission names; their own errors name their own files.
  m.world = std::make_shared<const sim::World>(world ? std::move(*world) : sim::World::loadFile(m.world_path));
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
  // The visibility cost's features come from S-UKF-LG's front end, or else from the landmark
  // camera: without S-UKF-LG the world must have landmarks.
  if (m.nmpc.transcription.visibility.enabled && m.estimator != core::EstimatorKind::kUkf &&
      m.world->landmarks().empty()) {
    const ConfigNode planner = root.child("planner");
    planner.fail(planner.has("visibility_cost") ? "visibility_cost" : "visibility",
                 "the visibility cost needs features: with estimator " + std::string(core::name(m.estimator)) +
                     " they are the world's landmarks, and " + m.world_path.string() + " has none (use estimator: ukf)");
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
  os << "  sensor " << core::name(sensor) << ", map " << core::name(map) << ", estimator " << core::name(estimator)
     << "\n";
  os << "  planner horizon " << planning::horizonMethodName(nmpc.geometry.horizon.method) << ", prediction "
     << prediction_s << " s\n";
  os << "  planner RRT attempts " << nmpc.rrt_attempts << " (unknown weight " << nmpc.rrt_unknown_weight
     << "), path reuse " << (nmpc.reuse_rrt_path ? "on" : "off") << ", transcription "
     << core::enumName(planning::kTranscriptionBackendNames, nmpc.transcription.solver) << " "
     << nmpc.transcription.max_iterations << " iterations, " << (nmpc.transcription.warm_start ? "warm" : "cold") << " starts, known space "
     << (nmpc.known_space ? "on" : "off") << "\n";
  os << "  " << nmpc.transcription.visibility.describe();
  if (map == core::MapMode::kObserved) {
    std::istringstream lines(mapping.describe() + nmpc.frontier.describe());
    for (std::string line; std::getline(lines, line);) os << "  " << line << "\n";
  }
  if (estimator == core::EstimatorKind::kUkf) os << "  " << estimation.describe() << "\n";
  if (estimation_margin_m > 0.0) {
    os << "  planner clearance +" << estimation_margin_m << " m for the estimate's error (RRT radius "
       << nmpc.geometry.rrt.radius_m << " m, transcription radius " << nmpc.transcription.obstacle_radius_m << " m)\n";
  }
  for (const auto& n : kTaskNames) os << "  task " << tasks.at(n).describe() << "\n";
  for (const auto& f : faults) os << "  fault " << f.text() << "\n";
  return os.str();
}

}  // namespace aerobat::apps
