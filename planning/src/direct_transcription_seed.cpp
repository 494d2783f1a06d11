#include "direct_transcription_seed.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "aerobat/core/rotation.hpp"

namespace aerobat::planning::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kUnbounded = std::numeric_limits<double>::max();
constexpr double kMinWidth = 1e-9;   // Ceres rejects lower >= upper
constexpr double kHardMargin = 0.1;  // hard bounds lie at least this far outside the soft ones
constexpr double kPitchHard = 0.5 * 3.14159265358979323846 - 0.02;
constexpr int kRoll = core::sx::kEuler;
constexpr int kPitch = core::sx::kEuler + 1;
constexpr int kYaw = core::sx::kEuler + 2;

/// Bounds shared by every knot (thesis eq. 4.1: x_min ≤ x_k ≤ x_max, u_min ≤ u_k ≤ u_max).
void stateInputBounds(const SeedContext& ctx, KnotVector& lo, KnotVector& hi) {
  const model::AirframeParams& a = ctx.dynamics.params();
  const TranscriptionOptions& o = ctx.options;
  lo.setConstant(-kUnbounded);
  hi.setConstant(kUnbounded);
  lo[core::sx::kPos + 2] = ctx.z_low_m;
  hi[core::sx::kPos + 2] = ctx.z_high_m;
  lo[kPitch] = -(0.5 * kPi - o.pitch_margin_rad);
  hi[kPitch] = 0.5 * kPi - o.pitch_margin_rad;
  for (int i = 0; i < 3; ++i) {
    lo[core::sx::kDefl + i] = -a.limits.deflection_max_rad[i];
    hi[core::sx::kDefl + i] = a.limits.deflection_max_rad[i];
    lo[core::sx::kOmega + i] = -o.omega_max_rad_s;
    hi[core::sx::kOmega + i] = o.omega_max_rad_s;
    lo[kX + core::su::kSurfaceRates + i] = -a.limits.surface_rate_max_rad_s[i];
    hi[kX + core::su::kSurfaceRates + i] = a.limits.surface_rate_max_rad_s[i];
  }
  // δ̇_t = a_t δ_t + b_t u_t keeps δ_t within the steady thrusts of the throttle range.
  lo[core::sx::kThrust] = a.limits.throttle_min * a.propeller.maxThrust_N();
  hi[core::sx::kThrust] = a.limits.throttle_max * a.propeller.maxThrust_N();
  lo[core::sx::kVel + 0] = o.vx_min_factor * a.limits.speed_min_mps;
  hi[core::sx::kVel + 0] = a.limits.speed_max_mps;
  for (int i = 1; i < 3; ++i) {
    lo[core::sx::kVel + i] = -a.limits.speed_max_mps;
    hi[core::sx::kVel + i] = a.limits.speed_max_mps;
  }
  lo[kX + core::su::kThrottle] = a.limits.throttle_min;
  hi[kX + core::su::kThrottle] = a.limits.throttle_max;
}

}  // namespace

core::StateVector unwrapToward(const core::StateVector& x, const core::StateVector& reference) {
  core::StateVector out = x;
  for (const int i : {kRoll, kYaw}) out[i] = reference[i] + core::wrapAngle(x[i] - reference[i]);
  return out;
}

bool makeBounds(const SeedContext& ctx, const core::StateVector& x_initial, const core::StateVector& x_final,
                const StateBox& final_box,
                Bounds& bounds, std::string& message) {
  const int n = ctx.intervals;
  KnotVector lo, hi;
  stateInputBounds(ctx, lo, hi);
  bounds.soft_lower.assign(static_cast<std::size_t>(n) + 1, lo);
  bounds.soft_upper.assign(static_cast<std::size_t>(n) + 1, hi);

  // Initial box: where it misses the state bounds, the box wins (the start is what it is).
  // Zero-width components are held fixed by the solver, so they get no soft bound.
  KnotVector& lo0 = bounds.soft_lower.front();
  KnotVector& hi0 = bounds.soft_upper.front();
  const StateBox& di = ctx.options.initial_box;
  for (int i = 0; i < kX; ++i) {
    const double a = x_initial[i] - di[i];
    const double b = x_initial[i] + di[i];
    lo0[i] = std::max(lo[i], a);
    hi0[i] = std::min(hi[i], b);
    if (lo0[i] > hi0[i]) {
      lo0[i] = a;
      hi0[i] = b;
    }
    if (di[i] <= 0.0) {
      lo0[i] = -kUnbounded;
      hi0[i] = kUnbounded;
    }
  }
  // Final box ∩ state bounds: missing the state bounds means no solution.
  KnotVector& loN = bounds.soft_lower.back();
  KnotVector& hiN = bounds.soft_upper.back();
  const StateBox& df = final_box;
  for (int i = 0; i < kX; ++i) {
    loN[i] = std::max(lo[i], x_final[i] - df[i]);
    hiN[i] = std::min(hi[i], x_final[i] + df[i]);
    if (!(loN[i] <= hiN[i])) {
      std::ostringstream os;
      os << "final box misses the state bounds in component " << i << ": [" << x_final[i] - df[i] << ", "
         << x_final[i] + df[i] << "] vs [" << lo[i] << ", " << hi[i] << "]";
      message = os.str();
      return false;
    }
  }

  // Hard bounds: the soft ones widened, so that the projection of LM steps rarely acts; pitch
  // stays clear of the Euler singularity. Fixed components get a wide box around x_i.
  bounds.hard_lower.resize(bounds.soft_lower.size());
  bounds.hard_upper.resize(bounds.soft_upper.size());
  for (std::size_t k = 0; k < bounds.soft_lower.size(); ++k) {
    for (int i = 0; i < kZ; ++i) {
      double a = bounds.soft_lower[k][i];
      double b = bounds.soft_upper[k][i];
      if (k == 0 && i < kX && di[i] <= 0.0) {
        a = x_initial[i] - 1.0;
        b = x_initial[i] + 1.0;
      } else if (a > -kUnbounded && b < kUnbounded) {
        const double w = std::max(0.25 * (b - a), kHardMargin);
        a -= w;
        b += w;
      } else {
        a = a > -kUnbounded ? a - kHardMargin : a;
        b = b < kUnbounded ? b + kHardMargin : b;
      }
      if (i == kPitch) {
        a = std::max(a, -kPitchHard);
        b = std::min(b, kPitchHard);
      }
      bounds.hard_lower[k][i] = a;
      bounds.hard_upper[k][i] = std::max(b, a + kMinWidth);
    }
  }
  return true;
}

bool prepareSolve(const SeedContext& ctx, const TranscriptionProblem& problem, core::StateVector& x_final,
                  Bounds& bounds, std::string& message) {
  if (!problem.x_initial.allFinite() || !problem.x_final.allFinite() || !problem.u_guess.allFinite()) {
    message = "initial state, final state or input guess is not finite";
    return false;
  }
  x_final = unwrapToward(problem.x_final, problem.x_initial);
  const StateBox& box = problem.final_box ? *problem.final_box : ctx.options.finalBoxFor(problem.at_goal);
  return makeBounds(ctx, problem.x_initial, x_final, box, bounds, message);
}

void coldSeed(const SeedContext& ctx, const TranscriptionProblem& problem, const core::StateVector& x_final,
              std::vector<KnotVector>& z, double& h) {
  const int n = ctx.intervals;
  const core::StateVector& xi = problem.x_initial;
  double duration = problem.guide_duration_s;
  if (!(duration > 0.0)) {
    const double speed = std::max(core::velocity(xi).norm(), 1.0);
    duration = (core::position(x_final) - core::position(xi)).norm() / speed;
  }
  h = std::clamp(duration / n, ctx.options.h_min_s, ctx.options.h_max_s);
  const std::vector<Eigen::Vector3d>& guide = problem.guide_p_W;
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    KnotVector& zk = z[static_cast<std::size_t>(k)];
    zk.head<kX>() = (1.0 - s) * xi + s * x_final;
    if (guide.size() >= 2) {
      const double g = s * static_cast<double>(guide.size() - 1);
      const auto j = std::min(static_cast<std::size_t>(g), guide.size() - 2);
      const double f = g - static_cast<double>(j);
      zk.head<3>() = (1.0 - f) * guide[j] + f * guide[j + 1];
    }
    zk.tail<kU>() = problem.u_guess;
    zk.segment<3>(kX + core::su::kSurfaceRates) =
        (core::deflections(x_final) - core::deflections(xi)) / (n * h);
  }
  // Ends exactly on the box centres (the guide may not start at x_i or end at x_f).
  z.front().head<3>() = core::position(xi);
  z.back().head<3>() = core::position(x_final);
}

void warmSeed(const SeedContext& ctx, const core::Trajectory& previous, const TranscriptionProblem& problem,
              const core::StateVector& x_final, std::vector<KnotVector>& z, double& h) {
  const int n = ctx.intervals;
  h = std::clamp(previous.h_s, ctx.options.h_min_s, ctx.options.h_max_s);
  const core::TimeNs t_end = previous.tEndNs();
  int last = 0;  // last knot inside the previous trajectory's span
  for (int k = 0; k <= n; ++k) {
    const core::TimeNs t = problem.t_start_ns + core::secondsToNs(k * h);
    if (t > t_end + 1000) break;  // 1 µs: knot times are rounded to ns
    KnotVector& zk = z[static_cast<std::size_t>(k)];
    zk.head<kX>() = previous.stateAt(t);
    zk.tail<kU>() = previous.inputAt(t);
    last = k;
  }
  // Align roll and yaw with the start (the estimate wraps them, the plan does not), and
  // blend the start gap out over the reused knots.
  const core::StateVector aligned = unwrapToward(z.front().head<kX>(), problem.x_initial);
  const core::StateVector shift = aligned - z.front().head<kX>();
  const core::StateVector gap = problem.x_initial - aligned;
  for (int k = 0; k <= last; ++k) {
    const double w = last > 0 ? 1.0 - static_cast<double>(k) / last : 1.0;
    z[static_cast<std::size_t>(k)].head<kX>() += shift + w * gap;
  }
  // Past the previous end: straight on to the new box centre, like the cold seed (the
  // previous end state is anywhere in its own box; integrating on from it drifts).
  const KnotVector z_last = z[static_cast<std::size_t>(last)];
  const core::StateVector xf = unwrapToward(x_final, z_last.head<kX>());
  for (int k = last + 1; k <= n; ++k) {
    const double s = static_cast<double>(k - last) / (n - last);
    KnotVector& zk = z[static_cast<std::size_t>(k)];
    zk.head<kX>() = (1.0 - s) * z_last.head<kX>() + s * xf;
    zk.tail<kU>() = z_last.tail<kU>();
    zk.segment<3>(kX + core::su::kSurfaceRates) =
        (core::deflections(xf) - z_last.segment<3>(core::sx::kDefl)) / ((n - last) * h);
  }
}

void clampToBounds(const Bounds& bounds, std::vector<KnotVector>& z) {
  for (std::size_t k = 0; k < z.size(); ++k) {
    z[k] = z[k].cwiseMax(bounds.soft_lower[k]).cwiseMin(bounds.soft_upper[k]);
    z[k] = z[k].cwiseMax(bounds.hard_lower[k]).cwiseMin(bounds.hard_upper[k]);
  }
}

}  // namespace aerobat::planning::detail
