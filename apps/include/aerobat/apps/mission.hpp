#pragma once
/// \file mission.hpp
/// A mission file (DESIGN.md §5 keys) loaded, overridden with `--set`, validated and resolved
/// into everything a run needs — world, airframe, trim, sensor and planner options, task
/// timing — before any thread starts. Every error is a core::ConfigError naming the file (or
/// `--set`), the dotted key, the bad value and what is allowed.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/apps/task_defaults.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/fault_spec.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/estimation/estimator_options.hpp"
#include "aerobat/mapping/mapping_options.hpp"
#include "aerobat/middleware/task_config.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/trim.hpp"
#include "aerobat/planning/nmpc_planner.hpp"
#include "aerobat/sim/sensor_options.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {

struct StartOptions {
  Eigen::Vector3d position_W = Eigen::Vector3d(0, 0, 1.5);
  double yaw_rad = 0.0;
  double speed_mps = 6.0;
};

struct GoalOptions {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  double tolerance_m = 0.5;
};

/// Uniform ± perturbation of the initial state (thesis §6.6.5: ±0.2 m, ±0.1 rad).
struct PerturbationOptions {
  double position_m = 0.2;
  double orientation_rad = 0.1;
};

struct DdsOptions {
  bool enabled = true;
  int domain = 0;
  std::string interface = "lo";  ///< network interface Cyclone DDS uses (DESIGN.md §6)
  double task_stats_hz = 2.0;     ///< rate of aerobat/task_stats (DESIGN.md §6: 2 Hz)
  double map_hz = 1.0;            ///< aerobat/map and aerobat/frontiers: on change and at least this often
  /// aerobat/camera/left: the left camera's image, when the flight renders frames (sensor:
  /// stereo with map: observed, or estimator: ukf); off by default (77 kB per 320x240 frame).
  bool camera = false;
  double camera_hz = 10.0;        ///< aerobat/camera/left at most this often (up to 10 Hz)
};

/// flight_log: what `run --out DIR` writes besides the CSV/JSONL files.
struct FlightLogOptions {
  bool mcap = true;                      ///< DIR/flight.mcap (mcap_sink.hpp)
  std::string compression = "zstd";      ///< flight.mcap chunk compression: zstd, lz4, none
  double map_hz = 2.0;                   ///< map and frontier messages in flight.mcap, at most this often
  /// The left camera in flight.mcap at most this often, when frames are rendered (ukf, or a
  /// stereo map); 0: none.
  double camera_hz = 2.0;
};

struct Mission {
  std::string name;
  /// tags: the classes of world the mission flies (generated worlds: `turn`, `room`, ...), for
  /// tables; the flight ignores them. Each a non-empty word of [A-Za-z0-9_.-].
  std::vector<std::string> tags;
  std::filesystem::path file;
  unsigned long seed = 1;
  std::filesystem::path world_path;
  std::filesystem::path airframe_path;
  StartOptions start;
  GoalOptions goal;
  PerturbationOptions perturbation;
  double time_limit_s = 60.0;
  core::SensorKind sensor = core::SensorKind::kLidar;
  core::MapMode map = core::MapMode::kKnown;
  core::EstimatorKind estimator = core::EstimatorKind::kTruth;
  int sim_substeps = 4;             ///< RK4 sub-steps per sim step

  sim::ImuOptions imu;
  sim::LidarOptions lidar;
  sim::CameraOptions camera;
  /// planner: and control: blocks (RRT, smoothing, horizon, transcription, TVLQR weights).
  planning::NmpcOptions nmpc;
  /// mapping: block (OctoMap, stereo reconstruction, frontier search; used with map: observed).
  mapping::MappingOptions mapping;
  /// planner.prediction_s: perfect map prediction horizon (thesis §6.4.2), s; 0 = none.
  /// Default planning::defaultPredictionS(horizon method).
  double prediction_s = 0.0;
  /// estimation: block (S-UKF-LG and its front end); read and validated for every estimator,
  /// used by `ukf`.
  estimation::EstimatorOptions estimation;
  /// planner.estimation_margin_m: added to the RRT and transcription clearance radii because
  /// the plan is made around the estimate, not the true position (default 0, off:
  /// docs/estimation.md, planner.estimation_margin_m).
  double estimation_margin_m = 0.0;
  /// control.hold_turn_s: when a policy runs out, the hold keeps the vehicle's yaw rate this
  /// long before it flies level and straight (control/level_flight_hold.hpp). 0 = level at once.
  double hold_turn_s = 0.0;
  DdsOptions dds;
  FlightLogOptions flight_log;
  std::map<std::string, middleware::TaskConfig> tasks;  ///< by task name
  /// faults: run-time faults to inject (fault_spec.hpp), in the order given; `--inject` adds more.
  std::vector<core::FaultSpec> faults;

  // Resolved at load time.
  std::shared_ptr<const sim::World> world;
  model::AirframeParams airframe;
  model::TrimResult trim;  ///< level flight at start.speed_mps
  control::InputLimits input_limits;  ///< the airframe's surface-rate and throttle limits

  [[nodiscard]] const middleware::TaskConfig& task(const std::string& name) const { return tasks.at(name); }
  /// Multi-line description printed once at start.
  [[nodiscard]] std::string describe() const;
};

/// Load `path`, apply `sets` (`key.sub=value`, in order), validate, and resolve the world,
/// airframe and trim. `seed_override` replaces the mission's seed when given.
[[nodiscard]] Mission loadMission(const std::filesystem::path& path, const std::vector<std::string>& sets,
                                  std::optional<unsigned long> seed_override = std::nullopt);

}  // namespace aerobat::apps
