#pragma once
/// \file failure_triage.hpp
/// Why a run failed (issue #19 part 4), read from its outputs folder (DESIGN.md §5):
/// summary.json (outcome, estimator), events.jsonl (estimator resets), plans.csv (feasible
/// per planning cycle), trajectory.csv (true position, position error) and, for collisions, the
/// world named in run.json. Classes, the first that applies:
///
///   estimator_divergence  the estimate was off by more than divergence_error_m at the end, or
///                         the estimator was reset within divergence_window_s of it
///   collision_floor_ceiling  collided with the floor or the ceiling: at the end the true
///                         position is nearer to one of them than to any wall
///   collision_past_goal   collided after coming within past_goal_m of the goal
///   collision_room        collided where the free space is wider than a corridor: a point
///                         within room_probe_m has more than room_half_width_m to every wall
///                         (pillars, free-standing obstacles under pillar_max_m2, not counted)
///   collision_corner      collided near walls that face two directions (corners, junctions,
///                         wall ends): hit normals within corner_radius_m differ by > 30°
///   collision_elsewhere   collided between parallel walls
///   no_feasible_plan      the time limit passed and the last `infeasible_cycles` planning
///                         cycles (K) produced no feasible plan (stuck without a plan)
///   timeout               the time limit passed otherwise
/// A collision is named by where it happened even when the planner had stopped finding plans
/// before it (a crash that has become unavoidable makes every plan infeasible): its detail
/// says how many cycles.
/// plus `none` (success), `aborted` and `incomplete` as the outcome says.

#include <filesystem>
#include <string>

#include <Eigen/Core>

namespace aerobat::sim {
class World;
}

namespace aerobat::apps {

enum class FailureClass {
  kNone,
  kEstimatorDivergence,
  kNoFeasiblePlan,
  kCollisionFloorCeiling,
  kCollisionPastGoal,
  kCollisionRoom,
  kCollisionCorner,
  kCollisionElsewhere,
  kTimeout,
  kAborted,
  kIncomplete,
};

/// Stable lower-case name (`collision_corner`, ...), for tables.
[[nodiscard]] const char* failureClassName(FailureClass c) noexcept;

struct TriageOptions {
  int infeasible_cycles = 5;          ///< K
  double divergence_error_m = 1.0;
  double divergence_window_s = 2.0;
  double past_goal_m = 2.0;
  double room_half_width_m = 2.6;     ///< wider than the 5 m corridors the benchmark draws
  double pillar_max_m2 = 4.0;
  double room_probe_m = 4.0;         ///< reaches a room's middle from its corner (2.8 m off both walls)
  double corner_radius_m = 3.0;
};

struct Triage {
  FailureClass failure = FailureClass::kNone;
  std::string outcome;                                  ///< summary.json's
  double t_s = 0.0;                                     ///< the end of the flight
  Eigen::Vector2d where_W = Eigen::Vector2d::Zero();    ///< true position at the end
  std::string detail;                                   ///< one line: the evidence
};

/// Classify the run in `run_dir`. `world` (may be null) is the run's world; when null and the
/// run collided, the world file named in run.json is loaded. Throws core::ConfigError when
/// summary.json or trajectory.csv is missing or unreadable.
[[nodiscard]] Triage triageRun(const std::filesystem::path& run_dir, const sim::World* world = nullptr,
                               const TriageOptions& options = {});

}  // namespace aerobat::apps
