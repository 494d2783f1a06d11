#pragma once
/// \file stack.hpp
/// The stack of one run: its channels and tasks, built by buildStack() — the wiring table
/// (stack.cpp). Like ros-realtime's reference-system builder, that one function lists every
/// task in data-flow order with its options and the endpoints of exactly the channels it uses;
/// `aerobat run --print-wiring` prints what it recorded (wiring.hpp).
///
/// Threads: built and destroyed on the main thread, before and after the executor runs.

#include <functional>
#include <memory>
#include <vector>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/control_task.hpp"
#include "aerobat/apps/dds_bridge.hpp"
#include "aerobat/apps/estimation_task.hpp"
#include "aerobat/apps/mapping_task.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/planning_task.hpp"
#include "aerobat/apps/sim_task.hpp"
#include "aerobat/apps/telemetry_task.hpp"
#include "aerobat/apps/wiring.hpp"
#include "aerobat/middleware/deadline_monitor.hpp"
#include "aerobat/middleware/executor.hpp"

namespace aerobat::apps {

/// What the stack needs from the run beyond the mission.
struct StackEnv {
  middleware::Executor& executor;        ///< gives the monitor and telemetry their statistics
  std::function<void()> request_stop;    ///< the sim ends the run with it
  std::unique_ptr<DdsBridge> dds;        ///< may be null (DDS off)
  bool quiet = false;                    ///< no progress line
  /// The clock the planner's wall-clock caps run on: the monotonic clock in real time, null in
  /// lockstep (iteration caps alone end the solves: bit-identical runs). Outlives the stack.
  const core::WallClock* planning_budget = nullptr;
  FlightRecorder* recorder = nullptr;    ///< telemetry hands it the logs; null: no outputs
  bool record_problems = false;          ///< plan records carry their problems (--record-problems)
  /// When the observed map's snapshots build their distance field: with the snapshot in the
  /// mapping task (real time, and lockstep with measured execution times), or on first use
  /// (lockstep with injected times: most snapshots are never planned on; same outputs).
  mapping::FieldBuild snapshot_field = mapping::FieldBuild::kNow;
};

/// Every channel and task of a run, owned in one place.
struct Stack {
  std::unique_ptr<Channels> channels = std::make_unique<Channels>();
  Wiring wiring;
  std::unique_ptr<SimTask> sim;
  std::unique_ptr<EstimationTask> estimation;
  std::unique_ptr<MappingTask> mapping;
  std::unique_ptr<PlanningTask> planning;
  std::unique_ptr<ControlTask> control;
  std::unique_ptr<middleware::DeadlineMonitor> monitor;
  std::unique_ptr<TelemetryTask> telemetry;

  /// The tasks in the executor's tie order (kTaskNames): in lockstep the sim samples the world
  /// first and telemetry drains last.
  [[nodiscard]] std::vector<middleware::Task*> tasks() const;
};

/// The initial state: trim at the start pose, perturbed uniformly (thesis §6.6.5).
[[nodiscard]] core::StateVector initialState(const Mission& mission);

/// The sim task's options: the mission's world, airframe, initial state, sensors and faults.
[[nodiscard]] SimTask::Options simOptions(const Mission& mission);

/// The true world as a fully known occupancy grid with its distance field (map: known).
[[nodiscard]] MapPtr knownMapSnapshot(const sim::World& world);

/// The level-flight hold of the mission's airframe, its LQR linearised at the level trim.
[[nodiscard]] control::LevelFlightHold levelFlightHold(const Mission& mission);

/// Build the stack of `mission` (the wiring table). Constructs every task — no thread starts.
[[nodiscard]] std::unique_ptr<Stack> buildStack(const Mission& mission, StackEnv env);

}  // namespace aerobat::apps
