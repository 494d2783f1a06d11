#pragma once
/// \file transcription_solver.hpp
/// The direct transcription's problem, result and solver interface (thesis §4.3, eq. 4.1–4.2,
/// eq. 5.2 with the visibility cost), shared by its two backends: DirectTranscription (Ceres,
/// an augmented Lagrangian solved by Levenberg–Marquardt; direct_transcription.hpp) and the
/// Ipopt interior-point backend (planning/src/ipopt_transcription.hpp). Both pose the same
/// NLP from the same seeds and accept a result on the same tolerances, checked the same way
/// after the solve; TranscriptionOptions::solver (`planner.solver`) picks one.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/time.hpp"
#include "aerobat/core/trajectory.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/core/wall_clock.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/planning/transcription_options.hpp"

namespace aerobat::planning {

/// One transcription problem.
struct TranscriptionProblem {
  core::TimeNs t_start_ns = 0;                            ///< time of x_0 (the predicted start)
  core::StateVector x_initial = core::StateVector::Zero();  ///< x_i, centre of the initial box
  core::StateVector x_final = core::StateVector::Zero();    ///< x_f, centre of the final box
  core::InputVector u_guess = core::InputVector::Zero();    ///< cold-start input (e.g. the trim input)
  /// Optional cold-start positions, equally spaced in time over guide_duration_s (e.g. the
  /// smoothed RRT path sampled up to the horizon point); any count ≥ 2, resampled to N + 1.
  std::vector<Eigen::Vector3d> guide_p_W;
  double guide_duration_s = 0.0;  ///< cold-start duration N h; 0 = |p_f − p_i| / |v_i|
  const mapping::DistanceField2D* field = nullptr;  ///< d(p) of the walls; null = open space
  bool at_goal = false;  ///< x_f is the mission goal: the final box is options.goal_box, not final_box
  /// When set, δ_f of this problem instead of options.final_box / goal_box (the planner's
  /// recovery box after an infeasible cycle, NmpcOptions::recovery).
  std::optional<StateBox> final_box;
  /// Features l_i of eq. 5.2 (world frame, newest first); used when options.visibility is
  /// enabled, the first visibility.max_features of them.
  std::vector<Eigen::Vector3d> features_W;
  /// > 0: a wall-clock cap on this solve, ms, beside options.max_solve_ms (the smaller of
  /// the two set applies; solveCapMs): what is left of the planning cycle's budget
  /// (NmpcOptions::cycle_budget_ms). Like max_solve_ms, it applies only with a clock.
  double max_solve_ms = 0.0;
};

/// The cap a solve of `problem` runs under, ms (0 = none): the smaller of options.max_solve_ms
/// and problem.max_solve_ms where set (> 0).
[[nodiscard]] inline double solveCapMs(const TranscriptionOptions& options, const TranscriptionProblem& problem) noexcept {
  const double a = options.max_solve_ms;
  const double b = problem.max_solve_ms;
  if (a > 0.0 && b > 0.0) return a < b ? a : b;
  return a > 0.0 ? a : (b > 0.0 ? b : 0.0);
}

struct TranscriptionStats {
  /// Solver runs: augmented-Lagrangian rounds (ceres) or Ipopt solves (ipopt); 0 when none
  /// ran (the seed was feasible, or the problem was refused before the solver).
  int al_rounds = 0;
  int iterations = 0;         ///< LM iterations (ceres) or Ipopt iterations (ipopt), summed over the runs
  double solve_ms = 0.0;      ///< time of solve() on the clock passed (0 without one; statistics only)
  double max_defect = 0.0;    ///< largest scaled HS defect of the result
  double max_violation_m = 0.0;  ///< largest obstacle / floor / ceiling violation of the result
  double max_bound = 0.0;        ///< largest bound / box violation, scaled like the defects
  double h_s = 0.0;           ///< knot spacing of the result
  bool warm_started = false;  ///< seeded from a previous solution
  bool hit_time_cap = false;  ///< max_solve_ms ended the solve (only with a clock)
  bool ended_hopeless = false;  ///< hopeless_infeasibility ended it (ceres)
  int extra_rounds = 0;         ///< rounds run past al_rounds (near_feasible_rounds; ceres)
  /// The visibility cost (options.visibility enabled): features in the cost, Σ_k Σ_i σ over
  /// knots 1..N of the first feasible iterate and of the result, and the iterations spent
  /// on the cost after the first feasible iterate (cost steps; restorations are in
  /// `iterations` only).
  int features = 0;
  double visibility_first_feasible = 0.0;
  double visibility = 0.0;
  int visibility_iterations = 0;
  std::string message;        ///< why it is infeasible (empty when feasible)
};

struct TranscriptionResult {
  bool feasible = false;        ///< defects and violation within tolerance (= trajectory.feasible)
  core::Trajectory trajectory;  ///< the last iterate (x, u, xdot = f(x_k, u_k), h, t_start)
  TranscriptionStats stats;
};

/// A transcription backend: one instance per planning task (it owns its solver and scratch
/// memory, sized by options.knots), called from that task's thread only.
class TranscriptionSolver {
 public:
  virtual ~TranscriptionSolver() = default;
  TranscriptionSolver(const TranscriptionSolver&) = delete;
  TranscriptionSolver& operator=(const TranscriptionSolver&) = delete;

  /// Solve `problem`. With `warm_start` (non-empty, and options.warm_start) the seed is that
  /// trajectory resampled on the new knot grid t_start + k h_prev (extrapolated by integrating
  /// its last input past its end), its initial-state gap to x_i blended out linearly;
  /// otherwise the seed interpolates x_i → x_f along the guide. With `clock`, max_solve_ms
  /// (> 0) caps the solve on it; without one (lockstep) iteration caps alone end it, and the
  /// result is the same for the same inputs, bit for bit.
  [[nodiscard]] virtual TranscriptionResult solve(const TranscriptionProblem& problem,
                                                  const core::Trajectory* warm_start = nullptr,
                                                  const core::WallClock* clock = nullptr) = 0;

  /// The r of d(p) ≥ r in use (options or the airframe's collision radius).
  [[nodiscard]] virtual double obstacleRadius() const noexcept = 0;
  [[nodiscard]] virtual const TranscriptionOptions& options() const noexcept = 0;

 protected:
  TranscriptionSolver() = default;
};

/// The backend options.solver names (ceres: DirectTranscription; ipopt: the Ipopt backend).
/// Throws core::ConfigError for invalid options.
[[nodiscard]] std::unique_ptr<TranscriptionSolver> makeTranscriptionSolver(const model::FixedWingDynamics& dynamics,
                                                                           const TranscriptionOptions& options);

}  // namespace aerobat::planning
