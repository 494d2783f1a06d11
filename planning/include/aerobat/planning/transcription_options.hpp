#pragma once
/// \file transcription_options.hpp
/// Options of the Hermite–Simpson direct transcription (thesis §4.3, eq. 4.1–4.2; §5.2.2):
/// grid, boxes, tolerances and the solver's iteration caps. Defaults are the thesis' / FR23's
/// figures where they give one (N = 10, h ∈ [0.001, 0.2] s, δ_f of §5.2.2); the rest are
/// marked "plausible" or "measured" below (the measurements: docs/benchmarks.md, solver
/// tuning).

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "aerobat/core/config.hpp"
#include "aerobat/core/enum_names.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/planning/visibility_options.hpp"

namespace aerobat::planning {

using StateBox = Eigen::Matrix<double, core::kStateDim, 1>;

/// Linear solver of the Levenberg–Marquardt steps (measured in tests/bench/bench_nmpc.cpp).
enum class TranscriptionLinearSolver : std::uint8_t {
  kSparseNormalCholesky,       ///< SuiteSparse CHOLMOD
  kSparseNormalCholeskyEigen,  ///< Eigen's SimplicialLDLT
  kDenseNormalCholesky,
  kDenseQr,
};

const char* linearSolverName(TranscriptionLinearSolver s) noexcept;

/// The NLP solver behind the transcription (`planner.solver`): Ceres (augmented Lagrangian
/// by Levenberg–Marquardt, DirectTranscription) or Ipopt (interior point with MUMPS and a
/// limited-memory Hessian, planning/src/ipopt_transcription.hpp). Measured side by side in
/// tests/bench/bench_nmpc.cpp (README, Solver backends).
enum class TranscriptionBackend : std::uint8_t { kCeres, kIpopt };

inline constexpr std::array<core::EnumName<TranscriptionBackend>, 2> kTranscriptionBackendNames{{
    {TranscriptionBackend::kCeres, "ceres"}, {TranscriptionBackend::kIpopt, "ipopt"}}};

/// Thesis §5.2.2: δ_f = [0.1, 0.1, 0.1, 0.1, 1, 0.1, 100, 100, 100, 100, 3, 3, 0.5, 0.5, 0.5, 0.5].
inline StateBox thesisFinalBox() {
  StateBox b;
  b << 0.1, 0.1, 0.1, 0.1, 1.0, 0.1, 100, 100, 100, 100, 3, 3, 0.5, 0.5, 0.5, 0.5;
  return b;
}

/// δ_f when x_f is the mission goal: the thesis box with any yaw. The goal is a position (a
/// tolerance sphere), not a pose; with the yaw held to ±0.1 rad about the path's heading, the
/// last plans before the goal turn infeasible whenever the vehicle comes in off the line, and
/// it misses the goal into the end wall (docs/mapping.md, goal_final_box).
inline StateBox goalFinalBox() {
  StateBox b = thesisFinalBox();
  b[5] = 3.1416;
  return b;
}

/// δ_f of a recovery cycle (NmpcOptions::recovery): the thesis box with the position ±0.5 m
/// (z ±0.3 m), roll ±0.3 rad, yaw ±0.5 rad and the body velocity's z and rates ±1.
inline StateBox recoveryFinalBox() {
  StateBox b = thesisFinalBox();
  b.head<3>() << 0.5, 0.5, 0.3;
  b[3] = 0.3;
  b[5] = 0.5;
  b.tail<4>().setConstant(1.0);
  return b;
}

/// Read a δ box (16 finite half-widths ≥ 0) at `key` of `node`, `fallback` when absent;
/// core::ConfigError naming the key and the entry otherwise.
StateBox readStateBox(const core::ConfigNode& node, const std::string& key, const StateBox& fallback);
/// "[a, b, …]" for printouts.
std::string formatStateBox(const StateBox& b);

struct TranscriptionOptions {
  TranscriptionBackend solver = TranscriptionBackend::kCeres;  ///< planner.solver: ceres | ipopt
  int knots = 10;          ///< N: intervals (knots x_0 … x_N), thesis §5.2.2
  double h_min_s = 0.001;  ///< knot spacing bounds (FR23)
  double h_max_s = 0.2;
  StateBox final_box = thesisFinalBox();               ///< δ_f around x_f
  StateBox goal_box = goalFinalBox();                  ///< δ_f when x_f is the goal (TranscriptionProblem::at_goal)
  /// δ_f of a problem without its own box: goal_box at the goal, else final_box.
  [[nodiscard]] const StateBox& finalBoxFor(bool at_goal) const noexcept { return at_goal ? goal_box : final_box; }
  /// δ_i around x_i. Default 0: x_0 = x_i exactly (components of zero width are held fixed,
  /// not bounded — see DirectTranscription); the thesis gives no figure, and TVLQR absorbs
  /// the gap between the predicted start and the state the vehicle really reaches.
  StateBox initial_box = StateBox::Zero();
  /// r of d(p) ≥ r: FR23's constraint radius (= the RRT radius). 0 = the airframe's collision
  /// radius, which leaves almost no margin in closed-loop flights (docs/benchmarks.md, solver
  /// tuning: obstacle radius).
  double obstacle_radius_m = 0.55;
  double floor_m = 0.0;              ///< z ≥ floor + r
  double ceiling_m = 3.0;            ///< z ≤ ceiling − r (the shipped worlds' wall_height)
  double defect_tolerance = 1e-3;    ///< max |defect_i| / defect_scale_i for feasible
  double obstacle_tolerance_m = 0.01;  ///< max obstacle / floor / ceiling violation for feasible
  /// Ceres (LM) iterations per augmented-Lagrangian round (docs/benchmarks.md); Ipopt gets
  /// al_rounds × max_iterations iterations in all (the same budget).
  int max_iterations = 15;
  int al_rounds = 4;        ///< augmented-Lagrangian rounds (Ceres)
  double max_solve_ms = 0.0;  ///< wall-clock cap on one solve; 0 = none; applies only with a clock (lockstep passes none)
  /// The Ceres backend's adaptive round budget (both off by default; docs/usage.md). A solve
  /// whose infeasibility (the largest of the scaled defect, the scaled bound violation and the
  /// obstacle violation in units of obstacle_scale_m) is still above `hopeless_infeasibility`
  /// after `hopeless_after_rounds` rounds ends there, infeasible (0 = never); one still
  /// infeasible after al_rounds rounds but within `near_feasible_infeasibility` gets up to
  /// `near_feasible_rounds` more (0 = none). max_solve_ms still caps the whole solve.
  double hopeless_infeasibility = 0.0;
  int hopeless_after_rounds = 2;
  int near_feasible_rounds = 0;
  double near_feasible_infeasibility = 0.05;
  bool warm_start = true;     ///< seed from the previous solution shifted in time
  /// The perception-aware cost of thesis eq. 5.2 (off by default: the feasibility problem of
  /// eq. 4.1–4.2). planner.visibility {…} or the shorthand planner.visibility_cost: W.
  VisibilityOptions visibility;

  // Code defaults, not in the YAML (documented for tests and benchmarks):
  /// Defect scaling: a unit scaled defect is 0.1 m, 0.1 rad, 0.1 rad, 0.2 N, 1 m/s, 1 rad/s.
  StateBox defect_scale = (StateBox() << 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.2, 1, 1, 1, 1, 1, 1).finished();
  double obstacle_scale_m = 0.1;   ///< obstacle residuals in units of 0.1 m (like positions)
  double pitch_margin_rad = 0.1;   ///< |pitch| ≤ π/2 − margin (Euler singularity)
  double omega_max_rad_s = 10.0;   ///< |ω_B,i| bound (plausible for a 0.12 kg aerobat)
  double vx_min_factor = 0.5;      ///< v_B,x ≥ factor × airframe speed_min (post-stall margin)
  /// Rounding ε of the inequality residuals (scaled units); 0 = exact hinge, which did no worse
  /// than any rounding tried (docs/benchmarks.md, solver tuning: inequality rounding).
  double hinge_smoothing = 0.0;
  double mu_initial = 1.0;         ///< augmented-Lagrangian penalty
  double mu_growth = 10.0;         ///< μ ← growth μ when the violation fell by less than 4×
  double mu_max = 1e6;
  TranscriptionLinearSolver linear_solver = TranscriptionLinearSolver::kSparseNormalCholesky;

  /// Read this struct's keys from the mission's `planner:` node, validating each with a
  /// ConfigError naming file and key: solver (ceres | ipopt), knots, h_min_s, h_max_s, final_box, goal_final_box (16 numbers each),
  /// initial_box (16), obstacle_radius_m, floor_m, ceiling_m, defect_tolerance,
  /// obstacle_tolerance_m, max_iterations, al_rounds, max_solve_ms, hopeless_infeasibility,
  /// hopeless_after_rounds, near_feasible_rounds, near_feasible_infeasibility, warm_start, and
  /// visibility / visibility_cost (VisibilityOptions::fromConfig).
  /// Other planner keys are left to their readers (PlanningOptions, NmpcOptions).
  static TranscriptionOptions fromConfig(const core::ConfigNode& planner);

  /// Check the invariants fromConfig establishes (for options built in code); throws
  /// core::ConfigError naming the field.
  void validate() const;

  /// One line per group, for the start-of-run printout.
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::planning
