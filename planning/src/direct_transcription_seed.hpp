#pragma once
/// \file direct_transcription_seed.hpp (internal)
/// Bounds and initial guesses of the direct transcription: the parameter boxes of eq. 4.1
/// (initial / final boxes ∩ state and input bounds) and the cold and warm seeds.

#include <string>
#include <vector>

#include "aerobat/core/trajectory.hpp"
#include "aerobat/planning/direct_transcription.hpp"
#include "direct_transcription_model.hpp"

namespace aerobat::planning::detail {

struct SeedContext {
  const model::FixedWingDynamics& dynamics;
  const TranscriptionOptions& options;
  int intervals;
  double z_low_m;   ///< floor + r (knots 1..N)
  double z_high_m;  ///< ceiling − r
};

/// Per-knot bounds of z_k = [x_k; u_k]. Soft: the bounds of eq. 4.1 (state and input bounds,
/// initial box on knot 0, final box ∩ state bounds on knot N), enforced as augmented-
/// Lagrangian inequalities (±max where there is none). Hard: Ceres parameter bounds, the soft
/// ones widened so that LM's step projection (which stalls convergence on an active bound)
/// rarely acts; they keep the iterates physical (pitch off the Euler singularity).
struct Bounds {
  std::vector<KnotVector> soft_lower, soft_upper;
  std::vector<KnotVector> hard_lower, hard_upper;
};

/// `x` with roll and yaw moved by multiples of 2π to lie within π of `reference`'s.
[[nodiscard]] core::StateVector unwrapToward(const core::StateVector& x, const core::StateVector& reference);

/// Bounds for every knot and the final box. False (with `message`) when the final box misses
/// the state bounds.
bool makeBounds(const SeedContext& ctx, const core::StateVector& x_initial, const core::StateVector& x_final,
                const StateBox& final_box,
                Bounds& bounds, std::string& message);

/// What both backends start a solve with: `x_final` (problem.x_final unwrapped toward x_i) and
/// the bounds (problem.final_box when set, else problem.at_goal picks options.goal_box). False
/// (with `message`) when a state or the input guess is not finite or the final box misses the
/// state bounds.
bool prepareSolve(const SeedContext& ctx, const TranscriptionProblem& problem, core::StateVector& x_final,
                  Bounds& bounds, std::string& message);

/// Straight interpolation x_i → x_f (positions along the guide when given), u = u_guess.
void coldSeed(const SeedContext& ctx, const TranscriptionProblem& problem, const core::StateVector& x_final,
              std::vector<KnotVector>& z, double& h);

/// `previous` resampled at t_start + k h_prev (a start on its knot grid shifts its knots
/// exactly), roll and yaw aligned with x_i and the gap x_i − x_prev(t_start) blended out over
/// the reused knots; knots past its end interpolate linearly to x_f (unwrapped).
void warmSeed(const SeedContext& ctx, const core::Trajectory& previous, const TranscriptionProblem& problem,
              const core::StateVector& x_final, std::vector<KnotVector>& z, double& h);

/// Project the seed into the soft, then the hard bounds (Ceres needs a start inside the
/// parameter bounds; the seeds already clamp h).
void clampToBounds(const Bounds& bounds, std::vector<KnotVector>& z);

}  // namespace aerobat::planning::detail
