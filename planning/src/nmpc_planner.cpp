#include "aerobat/planning/nmpc_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "aerobat/core/rotation.hpp"
#include "aerobat/model/linearization.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"
#include "aerobat/planning/path_timed.hpp"
#include "aerobat/planning/sensing_gap.hpp"

namespace aerobat::planning {

namespace {

/// Milliseconds since construction or restart() on an optional clock; always 0 without one.
class Stopwatch {
 public:
  explicit Stopwatch(const core::WallClock* clock) noexcept : clock_(clock), t0_ns_(now()) {}
  void restart() noexcept { t0_ns_ = now(); }
  [[nodiscard]] double ms() const noexcept { return clock_ != nullptr ? core::msSince(*clock_, t0_ns_) : 0.0; }

 private:
  [[nodiscard]] core::TimeNs now() const noexcept { return clock_ != nullptr ? clock_->nowNs() : 0; }
  const core::WallClock* clock_;
  core::TimeNs t0_ns_;
};

constexpr double kTrimStep_mps = 0.5;        // spacing of the trim table
constexpr double kSmoothedSampleStep_m = 0.2;  // PlanResult::smoothed_samples spacing
constexpr double kClearanceMargin_m = 0.02;  // horizon point moved to r + this

TranscriptionOptions bandedTranscription(const NmpcOptions& o, double radius_m) {
  TranscriptionOptions t = o.transcription;
  if (o.altitude_band) {
    // z ≥ floor + r and z ≤ ceiling − r: the band becomes floor/ceiling shifted by r.
    t.floor_m = std::max(t.floor_m, o.geometry.rrt.z_min_m - radius_m);
    t.ceiling_m = std::min(t.ceiling_m, o.geometry.rrt.z_max_m + radius_m);
  }
  return t;
}

/// Length of a waypoint path, m, with the stretches over unknown cells of `grid` weighted by
/// `unknown_weight` (sampled every cell).
double pathCost(const std::vector<Eigen::Vector3d>& w, const mapping::OccupancyGrid2D& grid, double unknown_weight) {
  double cost = 0.0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const Eigen::Vector3d d = w[i + 1] - w[i];
    const double len = d.norm();
    if (unknown_weight == 1.0 || grid.empty()) {
      cost += len;
      continue;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(len / grid.resolution())));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d p = w[i] + d * ((k + 0.5) / n);
      const bool unknown = grid.at(grid.worldToCell(p.head<2>())) == mapping::CellState::kUnknown;
      cost += (unknown ? unknown_weight : 1.0) * len / n;
    }
  }
  return cost;
}

/// Best of N: solved beats approximate beats unusable; among solved the cheaper path (see
/// pathCost), among approximate the one ending closer to the goal.
bool betterPath(const RrtResult& a, const RrtResult& b, const mapping::OccupancyGrid2D& grid, double unknown_weight) {
  if (a.usable() != b.usable()) return a.usable();
  if (!a.usable()) return false;
  const bool a_solved = a.status == RrtStatus::kSolved;
  const bool b_solved = b.status == RrtStatus::kSolved;
  if (a_solved != b_solved) return a_solved;
  if (!a_solved) return a.stats.goal_distance_m < b.stats.goal_distance_m;
  return pathCost(a.waypoints, grid, unknown_weight) < pathCost(b.waypoints, grid, unknown_weight);
}

/// A frontier group this close to the end of the plan a sensing gap continues is the one it
/// ended at; the walls within kGapWallRadius_m of its middle give the corridor's direction
/// (sensingGapPath).
constexpr double kGapFrontierRadius_m = 1.5;
constexpr double kGapWallRadius_m = 3.0;

/// A horizon point on a frontier: the midpoint of one, or where the path crosses one.
bool onFrontier(HorizonRule rule) noexcept {
  return rule == HorizonRule::kFrontierMidpoint || rule == HorizonRule::kFrontierIntersection;
}

}  // namespace

NmpcOptions NmpcOptions::fromConfig(const core::ConfigNode& planner, const core::ConfigNode& control) {
  NmpcOptions o;
  const NmpcOptions d;
  o.geometry = PlanningOptions::fromConfig(planner);
  o.transcription = TranscriptionOptions::fromConfig(planner);
  o.tvlqr = control::TvlqrOptions::fromConfig(control);
  o.latency_s = planner.getNumber("latency_s", d.latency_s, 0.0, 10.0);
  o.reuse_rrt_path = planner.get<bool>("reuse_rrt_path", d.reuse_rrt_path);
  o.altitude_band = planner.get<bool>("altitude_band", d.altitude_band);
  o.recovery = planner.get<bool>("recovery", d.recovery);
  o.recovery_final_box = readStateBox(planner, "recovery_final_box", d.recovery_final_box);
  o.exit.clear_m = planner.getNumber("exit_clear_m", d.exit.clear_m, 0.0, 50.0);
  o.exit.max_turn_rad = planner.getNumber("exit_max_turn_rad", d.exit.max_turn_rad, 0.0, 3.1416);
  const bool frontier_method = o.geometry.horizon.method != HorizonMethod::kTime;
  o.known_space = planner.get<bool>("known_space", frontier_method);
  const std::string choice = planner.getEnum("frontier_choice", frontier_method ? "cost" : "rrt", {"rrt", "cost"});
  o.frontier_cost_choice = frontier_method && choice == "cost";
  o.known_space_footprint_m =
      planner.getNumber("known_space_footprint_m", d.known_space_footprint_m, 0.0, 5.0);
  o.known_space_dilation_m = planner.getNumber("known_space_dilation_m", d.known_space_dilation_m, 0.0, 5.0);
  o.goal_free_radius_m = planner.getNumber("goal_free_radius_m", d.goal_free_radius_m, 0.0, 10.0);
  o.known_space_dilation_open_m =
      planner.getNumber("known_space_dilation_open_m", d.known_space_dilation_open_m, 0.0, 100.0);
  o.rrt_attempts = static_cast<int>(planner.getInt("rrt_attempts", d.rrt_attempts, 1, 64));
  o.rrt_unknown_weight = planner.getNumber("rrt_unknown_weight", d.rrt_unknown_weight, 1.0, 100.0);
  o.sensing_gap_s = planner.getNumber("sensing_gap_s", d.sensing_gap_s, 0.0, 10.0);
  o.sensing_gap_extension_m = planner.getNumber("sensing_gap_extension_m", d.sensing_gap_extension_m, 0.5, 50.0);
  o.sensing_gap_recovery_s = planner.getNumber("sensing_gap_recovery_s", d.sensing_gap_recovery_s, 0.0, 10.0);
  o.cycle_budget_ms = planner.getNumber("cycle_budget_ms", d.cycle_budget_ms, 0.0, 60'000.0);
  return o;
}

std::string NmpcOptions::describe() const {
  std::ostringstream os;
  os << geometry.describe() << transcription.describe() << tvlqr.describe() << "nmpc: latency " << latency_s
     << " s, control period " << control_period_s << " s, RRT path reuse " << (reuse_rrt_path ? "on" : "off")
     << ", RRT attempts " << rrt_attempts << " (unknown weight " << rrt_unknown_weight << ")" << ", known space " << (known_space ? "on" : "off") << " (footprint " << known_space_footprint_m << " m, dilation " << known_space_dilation_m << " m beyond " << known_space_dilation_open_m << " m of walls)";
  if (goal_free_radius_m > 0.0) os << ", goal free radius " << goal_free_radius_m << " m";
  os << ", frontier choice " << (frontier_cost_choice ? "cost" : "rrt")
     << ", recovery " << (recovery ? "box " + formatStateBox(recovery_final_box) : std::string("off"))
     << ", cycle budget ";
  if (cycle_budget_ms > 0.0) {
    os << cycle_budget_ms << " ms";
  } else {
    os << "off";
  }
  os << ", sensing gap ";
  if (sensing_gap_s > 0.0) {
    os << "after " << sensing_gap_s << " s (" << sensing_gap_extension_m << " m on, " << sensing_gap_recovery_s
       << " s after)";
  } else {
    os << "off";
  }
  os << ", exit heading ";
  if (exit.clear_m > 0.0) {
    os << exit.clear_m << " m clear within " << exit.max_turn_rad << " rad";
  } else {
    os << "off";
  }
  os << ", altitude band " << (altitude_band ? "on" : "off") << ", goal tolerance " << goal_tolerance_m << " m\n";
  return os.str();
}

NmpcPlanner::NmpcPlanner(const model::AirframeParams& airframe, const NmpcOptions& options, std::uint64_t seed)
    : options_(options),
      dynamics_(airframe),
      rrt_(options.geometry.rrt, seed),
      smoother_(options.geometry.smoothing),
      horizon_(makeHorizonSelector(options.geometry.horizon, options.frontier)),
      transcription_(makeTranscriptionSolver(dynamics_,
                                             bandedTranscription(options, options.transcription.obstacle_radius_m > 0.0
                                                                              ? options.transcription.obstacle_radius_m
                                                                              : airframe.collision_radius_m))),
      tvlqr_(options.tvlqr),
      chooser_(FrontierChoiceOptions{options.geometry.rrt.radius_m}) {
  const auto& lim = airframe.limits;
  for (double v = lim.speed_min_mps; v <= lim.speed_max_mps + 1e-9; v += kTrimStep_mps) {
    model::TrimResult t = model::trimLevelFlight(airframe, v);
    if (t.success) trims_.push_back(std::move(t));
  }
  if (trims_.empty()) {
    throw core::ConfigError("airframe '" + airframe.name + "': no level trim in its speed range; the planner needs one");
  }
}

NmpcPlanner::~NmpcPlanner() = default;

model::TrimResult NmpcPlanner::trimAt(double speed_mps) const {
  if (speed_mps <= trims_.front().airspeed_mps) return trims_.front();
  if (speed_mps >= trims_.back().airspeed_mps) return trims_.back();
  std::size_t i = 1;
  while (trims_[i].airspeed_mps < speed_mps) ++i;
  const model::TrimResult& a = trims_[i - 1];
  const model::TrimResult& b = trims_[i];
  const double f = (speed_mps - a.airspeed_mps) / (b.airspeed_mps - a.airspeed_mps);
  model::TrimResult t = a;
  t.airspeed_mps = speed_mps;
  t.x = (1.0 - f) * a.x + f * b.x;
  t.u = (1.0 - f) * a.u + f * b.u;
  t.pitch_rad = core::pitch(t.x);
  return t;
}

core::StateVector NmpcPlanner::horizonState(const HorizonPoint& horizon, const core::StateVector& start,
                                            const mapping::DistanceField2D* field) const {
  Eigen::Vector3d p = horizon.p_W;
  const double r = transcription_->obstacleRadius();
  if (field != nullptr) {
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector2d grad;
      const double d = field->distanceAndGradient(p.head<2>(), &grad);
      if (d >= r + kClearanceMargin_m || grad.norm() < 1e-9) break;
      p.head<2>() += (r + kClearanceMargin_m - d) * grad.normalized();
    }
  }
  const Eigen::Vector2d v_xy = horizon.v_W.head<2>();
  const double yaw = v_xy.norm() > 1e-6 ? std::atan2(v_xy.y(), v_xy.x()) : core::yaw(start);
  const model::TrimResult trim = trimAt(horizon.v_W.norm());
  return trim.stateAt(p, yaw);
}

core::TimeNs NmpcPlanner::startTime(core::TimeNs t_now_ns, const core::Trajectory* previous) const {
  const core::TimeNs earliest = t_now_ns + core::secondsToNs(options_.latency_s);
  if (previous == nullptr || !(previous->h_s > 0.0)) return earliest;
  // The first knot of the previous plan at or after `earliest`, if it leaves an interval of it.
  const double knots = core::nsToSeconds(earliest - previous->t_start_ns) / previous->h_s;
  const auto j = static_cast<int>(std::ceil(knots - 1e-6));
  if (j < 0 || j >= previous->intervals()) return earliest;
  return std::max(earliest, previous->t_start_ns + core::secondsToNs(j * previous->h_s));
}

bool NmpcPlanner::segmentValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const mapping::DistanceField2D& field) const {
  const double step = 0.5 * options_.geometry.rrt.motion_resolution_cells * field.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / std::max(step, 1e-3))));
  for (int i = 0; i <= n; ++i) {
    if (!rrt_.isValid(a + (b - a) * (static_cast<double>(i) / n), field)) return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> NmpcPlanner::reusablePath(const PlanRequest& request, const Eigen::Vector3d& start) const {
  const PlanResult* prev = request.previous;
  if (!options_.reuse_rrt_path || prev == nullptr || prev->rrt_status != RrtStatus::kSolved ||
      prev->rrt_path.size() < 2 || (prev->goal_W - request.goal_W).norm() > 1e-9) {
    return {};
  }
  const auto& w = prev->rrt_path;
  // The segment the start projects onto most closely; continue from its end.
  std::size_t best = 0;
  double best_d = 1e300;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const Eigen::Vector3d ab = w[i + 1] - w[i];
    const double t = std::clamp((start - w[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d = (w[i] + t * ab - start).norm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  std::vector<Eigen::Vector3d> path{start};
  path.insert(path.end(), w.begin() + static_cast<std::ptrdiff_t>(best) + 1, w.end());
  const mapping::DistanceField2D& field = request.map->distanceField();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!segmentValid(path[i], path[i + 1], field)) return {};
  }
  return path;
}

const mapping::DistanceField2D* NmpcPlanner::obstacleField(const PlanRequest& request, const PlanResult& res) {
  return request.known_field != nullptr && !res.sensing_gap ? request.known_field : &request.map->distanceField();
}

bool NmpcPlanner::updateSensingGap(const PlanRequest& request) {
  if (options_.sensing_gap_s <= 0.0 || options_.geometry.horizon.method == HorizonMethod::kTime) return false;
  if (request.map_age_s > options_.sensing_gap_s) {
    last_stale_ns_ = request.t_now_ns;
    return true;
  }
  // The gap lasts sensing_gap_recovery_s beyond the last stale map: a camera that saw nothing
  // for a second left the vehicle in a pocket of unknown space, with frontiers beside it and
  // behind, until the fan has swept the space round it again.
  return last_stale_ns_ >= 0 &&
         core::nsToSeconds(request.t_now_ns - last_stale_ns_) < options_.sensing_gap_recovery_s;
}

std::vector<Eigen::Vector3d> NmpcPlanner::sensingGapPath(const PlanRequest& request,
                                                         const Eigen::Vector3d& start) const {
  const core::Trajectory* last = request.last_feasible;
  if (last == nullptr || last->x.size() < 2) return {};
  // The rest of the last plan: its knots after the one nearest the start, about every
  // kGapKnotSpacing_m (the smoother needs corners, not every knot).
  constexpr double kGapKnotSpacing_m = 0.5;
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < last->x.size(); ++i) {
    const double d = (core::position(last->x[i]) - start).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  std::vector<Eigen::Vector3d> path{start};
  for (std::size_t i = nearest + 1; i < last->x.size(); ++i) {
    const Eigen::Vector3d p = core::position(last->x[i]);
    if ((p - path.back()).norm() >= kGapKnotSpacing_m || i + 1 == last->x.size()) path.push_back(p);
  }
  // Then straight on, as far as the RRT's clearance allows: out through the middle of the
  // frontier the plan ended at, along the way it opens (the corridor's way on, as far as the
  // map can tell), or without one near the end along the plan's final heading.
  const mapping::DistanceField2D& field = request.map->distanceField();
  const core::StateVector& x_end = last->x.back();
  Eigen::Vector3d end = core::position(x_end);
  end.z() = std::clamp(end.z(), options_.geometry.rrt.z_min_m, options_.geometry.rrt.z_max_m);
  const double yaw = x_end[core::sx::kEuler + 2];
  Eigen::Vector3d target = end + options_.sensing_gap_extension_m * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  const PlanResult* prev = request.previous;
  if (prev != nullptr && prev->sensing_gap && prev->rrt_path.size() >= 2) {
    // Still in the gap: on the way the last cycle chose (the plan it continues ends past the
    // frontier it set out from, among the fan's side frontiers).
    const Eigen::Vector3d way = prev->rrt_path.back() - prev->rrt_path[prev->rrt_path.size() - 2];
    if (way.head<2>().norm() > 1e-9) {
      target.head<2>() = end.head<2>() + options_.sensing_gap_extension_m * way.head<2>().normalized();
    }
  } else if (request.frontiers) {
    const mapping::OccupancyGrid2D& grid = request.current_grid != nullptr ? *request.current_grid : request.map->grid();
    if (const auto opening = frontierOpening(grid, *request.frontiers, end.head<2>(), kGapFrontierRadius_m)) {
      const Eigen::Vector2d way = wayOn(*opening, corridorAxis(grid, field, opening->middle_W, kGapWallRadius_m));
      target.head<2>() = opening->middle_W + options_.sensing_gap_extension_m * way;
    }
  }
  const Eigen::Vector3d dir = (target - end).normalized();
  const double length_to_target = (target - end).norm();
  const double step = std::max(0.5 * options_.geometry.rrt.motion_resolution_cells * field.resolution(), 1e-2);
  double reach = 0.0;
  for (double s = step; s <= length_to_target + 1e-9; s += step) {
    if (!rrt_.isValid(end + s * dir, field)) break;
    reach = s;
  }
  if (reach >= kGapKnotSpacing_m) path.push_back(end + reach * dir);
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!segmentValid(path[i], path[i + 1], field)) return {};
    length += (path[i + 1] - path[i]).norm();
  }
  return length >= 2.0 * kGapKnotSpacing_m ? path : std::vector<Eigen::Vector3d>{};
}

std::string NmpcPlanner::findPath(const PlanRequest& request, PlanResult& res) {
  const mapping::DistanceField2D& field = request.map->distanceField();
  const Eigen::Vector3d p_start = core::position(res.start_state);
  if (updateSensingGap(request)) res.rrt_path = sensingGapPath(request, p_start);
  if (!res.rrt_path.empty()) {
    res.sensing_gap = true;
    res.rrt_status = RrtStatus::kSolved;
    return "";
  }
  res.rrt_path = reusablePath(request, p_start);
  if (!res.rrt_path.empty()) {
    res.rrt_reused = true;
    res.rrt_status = RrtStatus::kSolved;
    return "";
  }
  // A start that drifted closer to a wall than the RRT clearance: plan from further out.
  Eigen::Vector3d p_rrt = p_start;
  p_rrt.z() = std::clamp(p_rrt.z(), options_.geometry.rrt.z_min_m, options_.geometry.rrt.z_max_m);
  for (int i = 0; i < 3 && !rrt_.isValid(p_rrt, field); ++i) {
    Eigen::Vector2d grad;
    const double d = field.distanceAndGradient(p_rrt.head<2>(), &grad);
    if (grad.norm() < 1e-9) break;
    p_rrt.head<2>() += (rrt_.requiredClearance(field) - d + kClearanceMargin_m) * grad.normalized();
  }
  // frontier_choice cost: grow the RRT to the chosen frontier's target cell instead of the goal.
  Eigen::Vector3d rrt_goal = request.goal_W;
  if (options_.frontier_cost_choice && request.frontiers) {
    const double yaw = core::yaw(res.start_state);
    res.frontier_choice = chooser_.choose(request.map->grid(), field, *request.frontiers, p_start.head<2>(),
                                          Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), request.goal_W.head<2>());
    if (res.frontier_choice) {
      // Aim at the middle of the frontier (its cell nearest the mean) when the RRT may end
      // there, else at the chooser's least-cost cell.
      const mapping::FrontierGroup& g = request.frontiers->groups[static_cast<std::size_t>(res.frontier_choice->group)];
      const Eigen::Vector2d mid = request.map->grid().cellCenter(g.nearest_to_mean);
      rrt_goal.head<2>() = rrt_.isValid(Eigen::Vector3d(mid.x(), mid.y(), rrt_goal.z()), field)
                               ? mid
                               : res.frontier_choice->target_W;
    }
  }
  // Best of N within one tree's time cap: a further tree starts only while the phase has used
  // less than rrt_time_cap_ms on the budget clock, or N capped trees can overrun the cycle
  // (docs/realtime.md, observed map in real time). No limit without a budget clock (lockstep:
  // bit-identical runs) or when the cap is 0.
  const core::WallClock* budget = request.budget_clock;
  const Stopwatch trees(budget);
  const double trees_budget_ms = budget != nullptr ? options_.geometry.rrt.time_cap_ms : 0.0;
  RrtResult rrt = rrt_.plan(p_rrt, rrt_goal, field, budget);
  for (int k = 1; k < options_.rrt_attempts; ++k) {
    if (trees_budget_ms > 0.0 && trees.ms() >= trees_budget_ms) break;
    RrtResult other = rrt_.plan(p_rrt, rrt_goal, field, budget);
    if (betterPath(other, rrt, request.map->grid(), options_.rrt_unknown_weight)) rrt = std::move(other);
  }
  res.rrt_status = rrt.status;
  res.rrt_path = rrt.waypoints;
  if (!rrt.usable()) return std::string("rrt: ") + rrtStatusName(rrt.status);
  if ((res.rrt_path.front() - p_start).norm() > 1e-9) res.rrt_path.insert(res.rrt_path.begin(), p_start);
  return "";
}

TimedPath NmpcPlanner::smoothAndSelect(const PlanRequest& request, PlanResult& res) {
  TimedPath path(smoother_.smooth(res.rrt_path), options_.geometry.speed);
  if (path.empty()) return path;
  for (double s = 0.0; s < path.length(); s += kSmoothedSampleStep_m) {
    res.smoothed_samples.push_back(path.positionAt(path.tAt(s)));
  }
  res.smoothed_samples.push_back(path.positionAt(path.duration()));
  HorizonContext ctx;
  ctx.map = request.map;
  ctx.current_grid = request.current_grid;
  ctx.frontiers = request.frontiers;
  ctx.goal_W = request.goal_W;
  ctx.goal_tolerance_m = options_.goal_tolerance_m;
  ctx.time_horizon_s = options_.geometry.horizon.time_horizon_s;
  ctx.p_vehicle_W = core::position(res.start_state);
  ctx.t_now_ns = request.t_now_ns;
  if (res.frontier_choice) ctx.chosen_group = res.frontier_choice->group;
  if (res.sensing_gap) {
    // Dead reckoning: no frontier to stop at, the time horizon on the continued plan.
    // Blind, it holds the speed the plan it continues ended at (frontier approaches end slow),
    // and the horizon lies that speed times the frontier horizon's time along the path.
    const double t_h = options_.frontier.max_horizon_s > 0.0 ? options_.frontier.max_horizon_s : ctx.time_horizon_s;
    // (The plan's end speed is free within the final box: capped at the start's, it cannot creep up.)
    const double v_end = request.last_feasible->x.back().segment<3>(core::sx::kVel).norm();
    const double v_start = res.start_state.segment<3>(core::sx::kVel).norm();
    const double v_hold = std::max(options_.geometry.speed.v_min_mps, std::min(v_end, v_start));
    res.horizon = TimeHorizonSelector().select(path, ctx);
    if (res.horizon.rule != HorizonRule::kGoal) {
      const double s_h = std::min(path.length(), v_hold * t_h);
      HorizonPoint& hp = res.horizon;
      hp.t_s = path.tAt(s_h);
      hp.s_m = s_h;
      hp.p_W = path.positionAt(hp.t_s);
      const Eigen::Vector3d v = path.velocityAt(hp.t_s);
      hp.v_W = v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized() * v_hold) : v;
      hp.rule = HorizonRule::kSensingGap;
    }
    res.x_final = horizonState(res.horizon, res.start_state, obstacleField(request, res));
    return path;
  }
  res.horizon = horizon_->select(path, ctx);
  if (request.known_field != nullptr) clipToKnownSpace(path, *request.known_field, res.horizon);
  const bool at_frontier = onFrontier(res.horizon.rule) || res.horizon.clipped_to_known;
  const double speed = res.horizon.v_W.norm();
  if (at_frontier && options_.frontier.approach_time_s > 0.0 && speed > 1e-6) {
    const double d = (res.horizon.p_W - core::position(res.start_state)).head<2>().norm();
    const double cap = std::max(options_.geometry.speed.v_min_mps, d / options_.frontier.approach_time_s);
    if (speed > cap) res.horizon.v_W *= cap / speed;
  }
  res.x_final = horizonState(res.horizon, res.start_state, obstacleField(request, res));
  return path;
}

void NmpcPlanner::clipToKnownSpace(const TimedPath& path, const mapping::DistanceField2D& known,
                                   HorizonPoint& hp) const {
  // Points on a frontier (a frontier midpoint, or where the path crosses a frontier) are pushed
  // inward across it by horizonState instead: moving them back along a path that meets the
  // frontier at a shallow angle, as round a corner, would put them next to the vehicle.
  if (onFrontier(hp.rule)) return;
  const double need = transcription_->obstacleRadius() + kClearanceMargin_m;
  if (known.distance(hp.p_W.head<2>()) >= need) return;
  // The first sample along the path that leaves known space; the horizon goes just before it.
  const auto& samples = path.samples();
  std::size_t last_good = 0;
  for (std::size_t i = 0; i < samples.size() && samples[i].t_s <= hp.t_s; ++i) {
    if (known.distance(samples[i].p_W.head<2>()) < need) break;
    last_good = i;
  }
  const double t = samples.empty() ? 0.0 : samples[last_good].t_s;
  hp.t_s = t;
  hp.p_W = path.positionAt(t);
  hp.v_W = path.velocityAt(t);
  hp.s_m = path.sAt(t);
  hp.clipped_to_known = true;
}

PlanResult NmpcPlanner::plan(const PlanRequest& request) {
  const Stopwatch total(request.timing_clock);
  const core::WallClock* budget = request.budget_clock;
  const bool cycle_budget = budget != nullptr && options_.cycle_budget_ms > 0.0;
  const core::TimeNs t_budget0_ns = cycle_budget ? request.budget_start_ns.value_or(budget->nowNs()) : 0;
  PlanResult res;
  res.seq = ++seq_;
  res.t_plan_ns = request.t_now_ns;
  res.goal_W = request.goal_W;
  const auto done = [&](const std::string& failure) {
    res.failure = failure;
    res.timings.total_ms = total.ms();
    return res;
  };
  if (request.map == nullptr) return done("no map");

  // 1. Start state (thesis §4.1), at t_now + latency snapped to the previous plan's knot grid.
  Stopwatch phase(request.timing_clock);
  const PlanResult* prev = request.previous;
  const core::Trajectory* warm = prev != nullptr && prev->feasible && options_.transcription.warm_start &&
                                         !prev->trajectory.empty()
                                     ? &prev->trajectory
                                     : nullptr;
  const core::TimeNs t_start_ns = startTime(request.t_now_ns, warm);
  CommandModel command = request.command;
  command.control_period_s = options_.control_period_s;
  res.start_state = predictStartState(dynamics_, request.x_now, request.t_now_ns,
                                      core::nsToSeconds(t_start_ns - request.t_now_ns), command);
  res.timings.predict_ms = phase.ms();
  if (!res.start_state.allFinite()) return done("start state prediction is not finite");

  // 2. RRT, or the previous path when it is still clear (fast path).
  phase.restart();
  const std::string path_failure = findPath(request, res);
  res.timings.rrt_ms = phase.ms();
  if (!path_failure.empty()) return done(path_failure);

  // 3–4. Smoothing, time parametrisation, horizon point (thesis §4.2–4.3).
  phase.restart();
  const TimedPath path = smoothAndSelect(request, res);
  res.timings.smoothing_ms = phase.ms();
  if (path.empty()) return done("smoothing produced an empty path");

  // 5. Direct transcription (thesis §4.3, eq. 4.1–4.2), seeded along the path to the horizon.
  phase.restart();
  TranscriptionProblem& problem = res.problem;
  problem.t_start_ns = t_start_ns;
  problem.x_initial = res.start_state;
  problem.x_final = res.x_final;
  problem.u_guess = trimAt(res.horizon.v_W.norm()).u;
  problem.field = obstacleField(request, res);
  problem.at_goal = res.horizon.rule == HorizonRule::kGoal;
  if (options_.recovery && prev != nullptr && !prev->feasible) {
    problem.final_box = transcription_->options().finalBoxFor(problem.at_goal).cwiseMax(options_.recovery_final_box);
    res.recovery = true;
  }
  if (request.features) problem.features_W = *request.features;  // used when visibility is on
  const int n = transcription_->options().knots;
  // Cold-start guide: the path up to the horizon's time on it. A frontier midpoint lies off the
  // path (the mean of the frontier the path crosses), and so may a frontier intersection (slid
  // along its frontier to clearance): the guide continues in a straight line
  // from the crossing to it, at the path's speed there, and the duration grows to match.
  const double off_path_m = (res.horizon.p_W - path.positionAt(res.horizon.t_s)).norm();
  const double v_cross = std::max(res.horizon.v_W.norm(), options_.geometry.speed.v_min_mps);
  const double t_extra = onFrontier(res.horizon.rule) && off_path_m > 1e-6 ? off_path_m / v_cross : 0.0;
  problem.guide_duration_s = res.horizon.t_s + t_extra;
  problem.guide_p_W = guidePositions(path, res.horizon.t_s, res.horizon.p_W, t_extra, n);
  if (cycle_budget) {
    // What the cycle has left caps the solve; 1 µs when nothing is left (a cap of 0 is none).
    constexpr double kNothingLeft_ms = 1e-3;
    problem.max_solve_ms = std::max(options_.cycle_budget_ms - core::msSince(*budget, t_budget0_ns), kNothingLeft_ms);
  }
  TranscriptionResult tr = transcription_->solve(problem, warm, request.budget_clock);
  problem.field = nullptr;  // the result does not keep the map alive
  res.transcription = tr.stats;
  res.trajectory = std::move(tr.trajectory);
  res.timings.transcription_ms = phase.ms();
  if (!tr.feasible) return done("transcription: " + tr.stats.message);

  // 6. TVLQR gains (thesis §4.4, eq. 4.3–4.4).
  phase.restart();
  control::TvlqrResult gains = tvlqr_.solve(res.trajectory, model::makeLinearization(dynamics_), res.seq);
  res.tvlqr = gains.stats;
  res.timings.tvlqr_ms = phase.ms();
  if (!gains.ok) return done("tvlqr: Riccati integration diverged");
  res.policy = std::move(gains.policy);
  // The heading a hold after this policy turns to (planner.exit_clear_m > 0): from the plan's end,
  // in the RRT's field (unknown = free: a plan to a frontier ends where known space ends, and
  // in known space alone every ray from there is short; measured, docs/usage.md).
  if (options_.exit.clear_m > 0.0) {
    const core::StateVector& x_end = res.trajectory.x.back();
    res.policy.exit_heading_rad = exitHeading(request.map->distanceField(), x_end.segment<2>(core::sx::kPos),
                                              x_end[core::sx::kEuler + 2],
                                              transcription_->options().obstacle_radius_m, options_.exit);
  }
  res.feasible = true;
  return done("");
}

}  // namespace aerobat::planning
