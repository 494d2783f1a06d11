#include "aerobat/planning/rrt_planner.hpp"

#include <algorithm>
#include <cmath>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>

namespace aerobat::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL keeps one RNG per object, seeded from a process-global sequence. These subclasses
// replace each seed with one drawn from our stream (the RNG members are protected).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRrt final : public og::RRT {
 public:
  SeededRrt(const ob::SpaceInformationPtr& si, std::uint32_t seed) : RRT(si) { rng_.setLocalSeed(seed); }
};

class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

/// A 32-bit seed from the stream; 0 is avoided (some RNG code treats 0 as "unset").
std::uint32_t drawSeed(core::Rng& rng) {
  const auto s = static_cast<std::uint32_t>(rng.next() >> 32);
  return s == 0 ? 1U : s;
}

Eigen::Vector3d toVector(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2]};
}

}  // namespace

const char* rrtStatusName(RrtStatus s) noexcept {
  switch (s) {
    case RrtStatus::kSolved: return "solved";
    case RrtStatus::kApproximate: return "approximate";
    case RrtStatus::kInvalidStart: return "invalid_start";
    case RrtStatus::kFailed: return "failed";
  }
  return "unknown";
}

RrtPlanner::RrtPlanner(const RrtOptions& options, std::uint64_t seed)
    : options_(options), rng_(core::Rng::stream(seed, "rrt")) {
  // OMPL informs on every solve ("RRT: Created N states"); no per-cycle logging in a task.
  // Process-wide, but planning is the only OMPL user.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

double RrtPlanner::requiredClearance(const mapping::DistanceField2D& field) const noexcept {
  return options_.radius_m + 0.5 * options_.motion_resolution_cells * field.resolution();
}

bool RrtPlanner::isValid(const Eigen::Vector3d& p_W, const mapping::DistanceField2D& field) const {
  if (!(p_W.z() >= options_.z_min_m && p_W.z() <= options_.z_max_m)) return false;
  return field.distance(p_W.x(), p_W.y()) >= requiredClearance(field);
}

namespace {

/// R³ space bounded by the field's grid and the flight band, with the seeded sampler.
std::shared_ptr<ob::RealVectorStateSpace> makeSpace(const mapping::DistanceField2D& field, const RrtOptions& o,
                                                    std::uint32_t sampler_seed) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0, field.minCorner().x());
  bounds.setHigh(0, field.maxCorner().x());
  bounds.setLow(1, field.minCorner().y());
  bounds.setHigh(1, field.maxCorner().y());
  bounds.setLow(2, o.z_min_m);
  bounds.setHigh(2, o.z_max_m);
  space->setBounds(bounds);
  // Each sampler the planner allocates gets the next seed of a fixed sequence.
  space->setStateSamplerAllocator([sampler_seed, n = std::make_shared<std::uint32_t>(0)](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, sampler_seed + 7919U * (*n)++);
  });
  return space;
}

/// Iteration cap (deterministic) or-ed with the wall-clock cap, which needs a clock. Evaluated
/// inline by RRT's loop (no watcher thread, unlike OMPL's timed conditions with a check interval).
ob::PlannerTerminationCondition makeTermination(const RrtOptions& o, const core::WallClock* clock, core::TimeNs t0_ns,
                                                std::uint64_t& checks, bool& hit_time_cap) {
  const auto max_iterations = static_cast<std::uint64_t>(std::max(o.max_iterations, 1));
  const bool timed = clock != nullptr && o.time_cap_ms > 0.0;
  // Truncated to whole nanoseconds, as a duration_cast of the cap would be.
  const core::TimeNs deadline_ns = t0_ns + static_cast<core::TimeNs>(o.time_cap_ms * static_cast<double>(core::kNsPerMs));
  return ob::PlannerTerminationCondition([&checks, &hit_time_cap, max_iterations, timed, clock, deadline_ns]() {
    ++checks;
    if (checks > max_iterations) return true;
    if (timed && clock->nowNs() >= deadline_ns) {
      hit_time_cap = true;
      return true;
    }
    return false;
  });
}

}  // namespace

RrtResult RrtPlanner::plan(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                           const mapping::DistanceField2D& field, const core::WallClock* clock) {
  const core::TimeNs t0_ns = clock != nullptr ? clock->nowNs() : 0;
  // Draw every seed up front: the stream advances the same way whatever this call does.
  const std::uint32_t sampler_seed = drawSeed(rng_);
  const std::uint32_t rrt_seed = drawSeed(rng_);
  const std::uint32_t simplifier_seed = drawSeed(rng_);

  RrtResult result;
  result.stats.goal_valid = isValid(goal_W, field);
  const auto finish = [&](RrtStatus status) {
    result.status = status;
    if (clock != nullptr) result.stats.solve_ms = core::msSince(*clock, t0_ns);
    if (!result.waypoints.empty()) result.stats.goal_distance_m = (result.waypoints.back() - goal_W).norm();
    return result;
  };
  if (!start_W.allFinite() || !goal_W.allFinite() || !isValid(start_W, field)) {
    return finish(RrtStatus::kInvalidStart);
  }

  const auto space = makeSpace(field, options_, sampler_seed);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([this, &field](const ob::State* s) { return isValid(toVector(s), field); });
  const double step_m = options_.motion_resolution_cells * field.resolution();
  si->setStateValidityCheckingResolution(std::clamp(step_m / space->getMaximumExtent(), 1e-6, 1.0));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space);
  ob::ScopedState<ob::RealVectorStateSpace> goal(space);
  for (unsigned i = 0; i < 3; ++i) {
    start[i] = start_W[i];
    goal[i] = goal_W[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  constexpr double kGoalThresholdM = 1e-6;  // the goal-bias sample lands exactly on the goal
  pdef->setStartAndGoalStates(start, goal, kGoalThresholdM);

  auto rrt = std::make_shared<SeededRrt>(si, rrt_seed);
  rrt->setGoalBias(options_.goal_bias);
  if (options_.range_m > 0.0) rrt->setRange(options_.range_m);
  rrt->setProblemDefinition(pdef);
  rrt->setup();

  const ob::PlannerStatus status =
      rrt->solve(makeTermination(options_, clock, t0_ns, result.stats.iterations, result.stats.hit_time_cap));
  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  const bool approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
  if ((!exact && !approximate) || !pdef->hasSolution()) return finish(RrtStatus::kFailed);

  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  result.stats.raw_waypoints = path.getStateCount();
  if (options_.simplify && path.getStateCount() > 2) {
    // Pruning (thesis §4.1): drop and shortcut vertices; nothing that adds curvature-free
    // vertices (B-spline smoothing is G2CBS's job).
    SeededSimplifier simplifier(si, simplifier_seed);
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    simplifier.reduceVertices(path);
  }
  result.waypoints.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) result.waypoints.push_back(toVector(path.getState(i)));
  if (result.waypoints.size() < 2) {
    result.waypoints.clear();
    return finish(RrtStatus::kFailed);
  }
  // An exact OMPL solution cannot end at an invalid goal, but never report one as solved.
  const bool at_goal = (result.waypoints.back() - goal_W).norm() <= 1e-3;
  return finish(exact && at_goal && result.stats.goal_valid ? RrtStatus::kSolved : RrtStatus::kApproximate);
}

}  // namespace aerobat::planning
