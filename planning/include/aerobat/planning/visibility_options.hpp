#pragma once
/// \file visibility_options.hpp
/// Options of the perception-aware visibility cost (thesis §5.1, eq. 5.1–5.2, after Frey,
/// Steiner and How 2019). Defaults: the cost is off; θ_max = 0.75 rad (half the camera's
/// 1.5 rad horizontal field of view), the feature window 0.2 s (thesis: "the last 20 time
/// steps"); eq. 5.2 has no weight, so 1.

#include <string>

#include "aerobat/core/config.hpp"

namespace aerobat::planning {

struct VisibilityOptions {
  bool enabled = false;
  double weight = 1.0;          ///< w of ½Σr² = w Σ(1 − σ); > 0
  double theta_max_rad = 0.75;  ///< θ_max of eq. 5.1, in (0, π]
  double window_s = 0.2;        ///< features observed within this long before the plan, s
  int max_features = 64;        ///< at most this many features per knot's cost
  /// Solver iterations spent on the cost after the first feasible iterate (all of them:
  /// cost steps and feasibility restorations). The thesis ran SNOPT capped at 5 major
  /// iterations; 5 reproduces that cap.
  int max_iterations = 15;
  /// Wall-clock cap on the cost phase, ms; applies only with a clock (real time), like
  /// max_solve_ms; 0 = none. Lockstep ends the phase on max_iterations alone.
  double max_ms = 20.0;
  /// The timing hold: while the cost is optimised, h stays that of the first feasible iterate
  /// and each knot's forward speed v_B,x within ± this of its value there (m/s); 0 = off, the
  /// plain eq. 5.2. Without it the cost's optimum lingers where the features are in view and
  /// sprints to the end box (docs/perception.md), and receding-horizon flight drifts in speed.
  double speed_band_mps = 0.25;

  /// Read `planner.visibility.{enabled, weight, theta_max_rad, window_s, max_features,
  /// max_iterations, max_ms, speed_band_mps}`, or
  /// the shorthand `planner.visibility_cost: W` (W ≥ 0; W > 0 means {enabled: true,
  /// weight: W}, W = 0 means off, so `--vary planner.visibility_cost=0,1` sweeps it). Giving
  /// both forms is a ConfigError naming both keys; every value is validated with a
  /// ConfigError naming file and key. Other planner keys are left to their readers.
  static VisibilityOptions fromConfig(const core::ConfigNode& planner);

  /// Check the invariants fromConfig establishes (for options built in code); throws
  /// core::ConfigError naming the field.
  void validate() const;

  /// One line, for the start-of-run printout.
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::planning
