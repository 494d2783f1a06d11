#pragma once
/// \file ipopt_transcription.hpp (internal)
/// The direct transcription's second backend (TranscriptionOptions::solver = ipopt): the NLP
/// of DirectTranscription (thesis §4.3, eq. 4.1–4.2; eq. 5.2 with the visibility cost) posed
/// to Ipopt's interior-point method as an Ipopt::TNLP, which has real bounds and inequality
/// constraints, so no augmented Lagrangian:
/// - Variables z_k = [x_k; u_k] (k = 0..N) and h. The bounds of eq. 4.1 are variable bounds:
///   state and input bounds, knot z within floor + r and ceiling − r, the final box ∩ state
///   bounds on z_N, the initial box on z_0 (components of zero width, the default, fixed at
///   x_i: Ipopt takes them out of the problem), h ∈ [h_min, h_max]. They are exactly the soft
///   bounds of the Ceres backend (direct_transcription_seed.hpp); Ceres' widened hard bounds
///   have no counterpart (an interior point never leaves its bounds).
/// - Constraints: the 16 HS defects of each interval, scaled by defect_scale, = 0; wall,
///   floor and ceiling at each collocation point and the wall at knots 1..N, in units of
///   obstacle_scale_m, ≥ 0 (knot 0 is exempt from the wall, as in the Ceres backend).
/// - Objective: zero (the thesis' feasibility problem), or with the visibility cost on
///   ½Σr² = w Σ(1 − σ) over knots 1..N (visibility_cost.hpp), as a second run (below).
/// - Jacobians: the HermiteSimpsonModel the Ceres backend evaluates (ceres::Jet autodiff of
///   the dynamics, chained analytically), the visibility gradient from the same Jet residual
///   as VisibilityKnotCost. Hessian: limited-memory (L-BFGS,
///   hessian_approximation = limited-memory); no exact second derivatives.
/// - Linear solver MUMPS (Debian's Ipopt build); output silenced (print_level 0, sb = yes, no
///   console journal); no options file is read.
///
/// Runs, mirroring the Ceres backend's phases: a seed that is already feasible is the result
/// (no run). Otherwise one feasibility run (zero objective, at most al_rounds × max_iterations
/// Ipopt iterations, the Ceres backend's total iteration budget) stops at the first iterate
/// that meets the tolerances. With the cost on and a feasible iterate, a cost run minimises
/// ½Σr² from it (at most visibility.max_iterations iterations, monotone barrier from the
/// feasibility run's multipliers; with the timing hold, h fixed and each knot's v_B,x within
/// the band of the first feasible iterate's, as in the Ceres backend); when its last iterate
/// is infeasible, a restoration run (zero objective, at most max_iterations iterations) goes
/// from there to its first feasible iterate. Every feasible iterate met is compared on Σσ and
/// the best is the result, so a plan with the cost is never less visible than the first
/// feasible point. Statistics: al_rounds counts the Ipopt runs, iterations their iterations,
/// visibility_iterations the cost run's.
///
/// Acceptance is the Ceres backend's, checked the same way (detail::measureConstraints on
/// the HermiteSimpsonModel) at every Ipopt iterate, independently of Ipopt's own tests:
/// largest scaled defect and bound violation ≤ defect_tolerance, obstacle / floor / ceiling
/// violation ≤ obstacle_tolerance_m.
///
/// Determinism: no time limit is given to Ipopt; with a clock, max_solve_ms (and
/// visibility.max_ms for the cost run) end a run from the per-iteration callback on that
/// clock; without one (lockstep) iteration caps alone end it. Repeated solves in one process
/// give bit-identical results (tests), but not always across processes: in full-stack
/// flights results have differed in the last digit between runs of one binary (the default
/// mission, from t ≈ 16.6 s), after which the closed loop diverges. Unexplained; likely
/// alignment-dependent kernels in the BLAS under MUMPS (ATLAS here) with heap addresses that
/// vary between runs of the multi-threaded stack. The Ceres backend has no such dependence.

#include <memory>

#include "aerobat/planning/transcription_solver.hpp"

namespace aerobat::planning {

/// One instance per planning task (it owns its Ipopt application and scratch memory), called
/// from that task's thread only.
class IpoptTranscription final : public TranscriptionSolver {
 public:
  IpoptTranscription(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options);
  ~IpoptTranscription() override;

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
