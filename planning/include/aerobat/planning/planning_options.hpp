#pragma once
/// \file planning_options.hpp
/// Options of the geometric front half of the planning pipeline (thesis ch. 4 steps 1–2 and
/// §4.3's horizon point): RRT, G2CBS smoothing, curvature→speed map, horizon selection.
/// Defaults are the thesis' / FR23's figures where they give one (goal bias 10 %, κ_max = 2 m⁻¹,
/// T_H = 1 s); the rest are marked "plausible" below.

#include <string>

#include "aerobat/core/config.hpp"

namespace aerobat::planning {

/// RRT in R³ (thesis §4.1).
struct RrtOptions {
  double goal_bias = 0.1;        ///< probability of sampling the goal (thesis §4.1: 10 %)
  double radius_m = 0.55;        ///< required clearance of every state and edge (FR23 constraint radius)
  double time_cap_ms = 20.0;     ///< wall-clock cap on one solve; 0 = none; applies only with a clock (lockstep passes none)
  int max_iterations = 10000;    ///< iteration cap: the deterministic termination condition (docs/benchmarks.md)
  double z_min_m = 0.8;          ///< flight band (plausible for a 3 m high hallway)
  double z_max_m = 2.2;
  // Not in the YAML (code defaults, documented for tests and benchmarks):
  double range_m = 0.0;                  ///< RRT step length; 0 = OMPL's default (20 % of the space extent)
  double motion_resolution_cells = 0.5;  ///< edge checking step, in cells of the distance field
  bool simplify = true;                  ///< OMPL PathSimplifier: reduceVertices + shortcutPath
};

/// G2CBS corner smoothing (thesis §4.2, Yang & Sukkarieh 2010).
struct SmoothingOptions {
  double kappa_max = 2.0;               ///< m⁻¹ (FR23)
  double straight_angle_rad = 1e-3;     ///< turns below this are left as a straight join
};

/// Curvature → speed map v(s) = max(v_min, v_max − m κ(s)) (thesis §4.2).
struct SpeedOptions {
  double v_max_mps = 5.0;            ///< plausible: T_H = 1 s ≈ 4–5 m of path (FR23)
  double v_min_mps = 2.0;            ///< floor so t = ∫ ds / v stays finite on tight turns
  double curvature_gain = 1.0;       ///< m of the thesis, (m/s) per (1/m)
  double sample_ds_m = 0.02;         ///< arc-length sampling step of the time parametrisation
};

enum class HorizonMethod {
  kTime,                ///< thesis §4.3: point at T_H along the path (or the goal)
  kFrontierMidpoint,    ///< thesis §6.4.1 (later issue)
  kFrontierPrediction,  ///< thesis §6.4.3 (later issue)
};

/// Config spelling of a method ("time", "frontier_midpoint", "frontier_prediction").
const char* horizonMethodName(HorizonMethod m) noexcept;

struct HorizonOptions {
  HorizonMethod method = HorizonMethod::kTime;
  double time_horizon_s = 1.0;  ///< T_H (FR23)
};

struct PlanningOptions {
  RrtOptions rrt;
  SmoothingOptions smoothing;
  SpeedOptions speed;
  HorizonOptions horizon;

  /// Read this struct's keys from the mission's `planner:` node, validating each (range,
  /// allowed values, cross-key order) with a ConfigError naming file and key:
  ///   rrt_goal_bias, rrt_radius_m, rrt_time_cap_ms, rrt_max_iterations, z_min_m, z_max_m,
  ///   kappa_max, v_max_mps, v_min_mps, speed_curvature_gain, horizon, time_horizon_s.
  /// Other planner keys (rate_hz, knots, prediction_s, visibility_cost, ...) are left to
  /// their readers; the caller runs rejectUnknownKeys() once everyone has read.
  static PlanningOptions fromConfig(const core::ConfigNode& planner);

  /// One line per option, for the start-of-run printout.
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::planning
