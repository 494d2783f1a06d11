#pragma once
/// \file direct_transcription.hpp
/// Hermite–Simpson direct transcription of the thesis' feasibility problem (§4.3, eq. 4.1–4.2)
/// solved with Ceres:
///   find x_k, u_k (k = 0..N), h  s.t.  HS defects d_k = 0,  x_N ∈ x_f ± δ_f,  x_0 ∈ x_i ± δ_i,
///   state and input bounds,  d(p) ≥ r at knots and collocation points,  floor + r ≤ z ≤
///   ceiling − r,  h ∈ [h_min, h_max].
///
/// How the NLP is posed for a least-squares solver (Ceres has parameter bounds only):
/// - Residuals of an augmented Lagrangian, all scaled (defects and state bounds by
///   TranscriptionOptions::defect_scale, inputs by 1 rad/s and 0.1 throttle, positions by
///   obstacle_scale_m): HS defects as equalities; as inequalities g ≥ 0 the obstacle, floor and
///   ceiling constraints at collocation points and knots 1..N, and the "soft" bounds — state
///   bounds (deflection limits, thrust range, |pitch| ≤ π/2 − margin, v_B and ω_B ranges, knot
///   z within floor/ceiling), input bounds (surface rates, throttle), the final box
///   (x_f ± δ_f ∩ state bounds) and non-zero-width parts of the initial box. Each round
///   minimises Σ μ/2 |c + λ/μ|² + Σ μ/2 max(0, λ/μ − g)² with Levenberg–Marquardt (zero cost:
///   the thesis' feasibility problem). A round that stalls infeasible updates λ ← λ + μ c,
///   λ ← max(0, λ − μ g) and grows μ when the violation fell by less than 4×; a round that was
///   only cut short by its iteration cap continues unchanged.
/// - The visibility cost (thesis eq. 5.2, options.visibility enabled, features given): once an
///   iterate is feasible, the solve goes on minimising ½Σr² of the visibility residuals
///   (visibility_cost.hpp) plus the augmented Lagrangian, with fresh multipliers and
///   μ ≥ kVisibilityMu, updating λ ← λ + μc after each round (the first-order update of a
///   problem with a cost). A round that ends infeasible is followed by a feasibility
///   restoration: a zero-cost round (multipliers zero, the cost residuals off) that stops at
///   the first feasible iterate. Every feasible iterate met is compared on Σσ; the best is
///   the result, so a plan with the cost is never less visible than the first feasible point
///   and always meets the same tolerances. visibility.max_iterations caps the cost steps
///   (5 = the thesis' SNOPT cap); a round that improves Σσ by less than 1e-6 relative ends it.
///   With a clock, visibility.max_ms caps the cost phase's wall time too (real time: the
///   plan keeps its deadline; the best feasible iterate so far is the result). With the timing
///   hold (visibility.speed_band_mps > 0) h is held and each knot's v_B,x kept within the
///   band of the first feasible iterate's.
/// - Bounds as residuals, not parameter bounds: LM projects a step that crosses a parameter
///   bound without its model knowing, which stalled convergence whenever a bound was active
///   (docs/benchmarks.md, solver tuning). Parameter bounds remain, widened
///   (by a quarter of each range, at least 0.1), as a backstop that keeps iterates physical;
///   h keeps its exact bounds [h_min, h_max]. Components of x_0 with a zero-width initial box
///   (the default) are held fixed at x_i (ceres::SubsetManifold).
/// - Acceptance: only when the largest scaled defect and the largest scaled bound violation
///   are ≤ defect_tolerance and the largest obstacle / floor / ceiling violation is
///   ≤ obstacle_tolerance_m (m) — checked after every LM iteration, which ends the solve as
///   soon as they hold. Soft bounds may thus be exceeded by up to the tolerance (e.g.
///   1e-4 rad of deflection, 1e-4 of throttle); the controller clamps inputs anyway.
/// - Jacobians are exact: one autodiff pass per knot and collocation point per evaluation,
///   shared by all residuals through a Ceres EvaluationCallback, chained analytically.
/// - Knot 0 is exempt from the wall constraint (its position is fixed by the start).
/// - Linear solver: SPARSE_NORMAL_CHOLESKY (SuiteSparse), measured against Eigen's sparse
///   Cholesky and DENSE_NORMAL_CHOLESKY / DENSE_QR in tests/bench/bench_nmpc.cpp.
///
/// Determinism: single-threaded Ceres with iteration caps only gives the same result for the
/// same inputs, bit for bit. The wall-clock cap max_solve_ms (> 0) applies only with a clock
/// passed to solve(), which can then end a solve early (statistics say so); without one
/// (lockstep) iteration caps alone end it, and Ceres gets no time limit either.

#include <memory>

#include "aerobat/planning/transcription_solver.hpp"

namespace aerobat::planning {

/// The Ceres backend (TranscriptionOptions::solver = ceres). Plain algorithm class: one
/// instance per planning task (it owns the Ceres problem and scratch memory, sized by
/// options.knots), called from that task's thread only.
class DirectTranscription final : public TranscriptionSolver {
 public:
  DirectTranscription(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options);
  ~DirectTranscription() override;

  /// See TranscriptionSolver::solve and the file comment (the cap max_solve_ms).
  [[nodiscard]] TranscriptionResult solve(const TranscriptionProblem& problem,
                                          const core::Trajectory* warm_start = nullptr,
                                          const core::WallClock* clock = nullptr) override;

  [[nodiscard]] double obstacleRadius() const noexcept override;
  [[nodiscard]] const TranscriptionOptions& options() const noexcept override;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerobat::planning
