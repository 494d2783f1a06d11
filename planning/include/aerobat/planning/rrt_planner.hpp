#pragma once
/// \file rrt_planner.hpp
/// Geometric RRT in R³ = (x, y, z) from the vehicle's (predicted) position to the goal, with
/// goal bias and pruning (thesis §4.1), on OMPL's ompl::geometric::RRT. A state is valid when
/// its clearance in the 2D distance field is at least the RRT radius (the world is 2.5D,
/// thesis §6.2) and z lies in the flight band.
///
/// Determinism: OMPL's global seed (ompl::RNG::setSeed) can be set once per process only, so
/// it is not used. Every random source this planner touches gets a local seed drawn from a
/// core::Rng stream instead: the state sampler (a seeded RealVectorStateSampler installed as
/// the space's sampler allocator), the RRT's goal-bias coin (RRT::rng_) and the
/// PathSimplifier's RNG. Two planners built with the same seed give the same sequence of
/// plans for the same problems, within one process and across runs, as long as the
/// iteration cap (not the wall-clock time cap) ends each solve: the time cap applies only
/// with a clock passed to plan(), and lockstep runs pass none. (OMPL's GNAT nearest-neighbour structure picks pivots with
/// its own unseeded RNG, but its queries are exact, so results do not depend on them.)

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/core/wall_clock.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/planning/planning_options.hpp"

namespace aerobat::planning {

enum class RrtStatus : std::uint8_t {
  kSolved,        ///< waypoints end at the goal
  kApproximate,   ///< no path to the goal within the caps; waypoints end at the tree node closest to it
  kInvalidStart,  ///< the start violates the clearance or the z band; no waypoints
  kFailed,        ///< nothing usable (e.g. the tree never grew); no waypoints
};

const char* rrtStatusName(RrtStatus s) noexcept;

struct RrtStats {
  std::uint64_t iterations = 0;   ///< RRT loop iterations (termination-condition checks)
  double solve_ms = 0.0;          ///< tree growth + simplification on the clock passed (0 without one; statistics only)
  std::size_t raw_waypoints = 0;  ///< before simplification
  double goal_distance_m = 0.0;   ///< distance from the last waypoint to the goal
  bool goal_valid = false;        ///< the goal itself satisfies the clearance and z band
  bool hit_time_cap = false;      ///< the wall-clock cap (with a clock), not the iteration cap, ended the search
};

struct RrtResult {
  RrtStatus status = RrtStatus::kFailed;
  std::vector<Eigen::Vector3d> waypoints;  ///< p_W, start first; empty unless solved/approximate
  RrtStats stats;

  [[nodiscard]] bool usable() const noexcept {
    return status == RrtStatus::kSolved || status == RrtStatus::kApproximate;
  }
};

/// Plain algorithm class: one instance per planning task, called from that task's thread
/// only. Builds the OMPL problem per call (the map and its bounds change between calls).
class RrtPlanner {
 public:
  /// `seed` is the run seed; the planner draws its own "rrt" stream from it.
  RrtPlanner(const RrtOptions& options, std::uint64_t seed);

  /// Plan from `start_W` to `goal_W` in `field` (x, y bounds = the field's grid, z = band).
  /// With `clock`, rrt_time_cap_ms (> 0) ends the search once that much time has passed on
  /// it; without one only the iteration cap does (bit-identical runs).
  [[nodiscard]] RrtResult plan(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                               const mapping::DistanceField2D& field, const core::WallClock* clock = nullptr);
  [[nodiscard]] RrtResult plan(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                               const mapping::MapSnapshot& map, const core::WallClock* clock = nullptr) {
    return plan(start_W, goal_W, map.distanceField(), clock);
  }

  /// The validity test the planner applies to states (clearance ≥ radius + edge margin, z band).
  [[nodiscard]] bool isValid(const Eigen::Vector3d& p_W, const mapping::DistanceField2D& field) const;
  /// Clearance the planner demands of a state: radius plus half the edge-checking step, so
  /// that every point of an accepted edge, not only the checked ones, has clearance ≥ radius
  /// (the distance field is 1-Lipschitz up to interpolation error).
  [[nodiscard]] double requiredClearance(const mapping::DistanceField2D& field) const noexcept;

  [[nodiscard]] const RrtOptions& options() const noexcept { return options_; }

 private:
  RrtOptions options_;
  core::Rng rng_;
};

}  // namespace aerobat::planning
