#include "ipopt_transcription.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <vector>

#include <coin/IpIpoptApplication.hpp>

#include "aerobat/planning/visibility_cost.hpp"
#include "direct_transcription_model.hpp"
#include "direct_transcription_seed.hpp"
#include "ipopt_transcription_nlp.hpp"

namespace aerobat::planning {

namespace {

using detail::KnotVector;
using detail::kU;
using detail::kX;

/// Ipopt's bound push of the starting point into the interior (bound_push, bound_frac;
/// default 1e-2): seeds often sit on bounds (the clamp, the final box) and a smaller push keeps
/// them (measured: docs/benchmarks.md, transcription backends).
constexpr double kBoundPush = 1e-4;
/// Initial barrier parameter of the feasibility runs (Ipopt's default 0.1; measured with the
/// adaptive rule, 1e-3 and 1e-2 in docs/benchmarks.md).
constexpr double kFeasibilityMuInit = 1e-4;

const char* statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "converged";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::User_Requested_Stop: return "stopped";
    case Ipopt::Feasible_Point_Found: return "feasible point found";
    case Ipopt::Maximum_Iterations_Exceeded: return "iteration cap";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    default: return "error";
  }
}

}  // namespace

class IpoptTranscription::Impl {
 public:
  Impl(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options);

  TranscriptionResult solve(const TranscriptionProblem& problem, const core::Trajectory* warm_start,
                            const core::WallClock* clock);

  [[nodiscard]] double radius() const noexcept { return radius_; }
  [[nodiscard]] const TranscriptionOptions& options() const noexcept { return options_; }

 private:
  enum class Phase : std::uint8_t { kFeasibility, kCost };

  /// The most visible feasible iterate met (the first feasible one in a feasibility run).
  struct Best {
    bool have = false;
    double visibility = 0.0;
    std::vector<KnotVector> z;
    double h = 0.0;
  };

  [[nodiscard]] detail::ConstraintMeasure measure() {
    model_.evaluate(s_.z, s_.h, false);
    nlp_->invalidate();  // the model now holds s_.z, not Ipopt's last point
    return detail::measureConstraints(model_, s_.z, obstacles_, bounds_, inv_scale_);
  }
  [[nodiscard]] bool feasible(const detail::ConstraintMeasure& m) const {
    return m.max_defect <= options_.defect_tolerance && m.max_bound <= options_.defect_tolerance &&
           m.max_violation_m <= options_.obstacle_tolerance_m;
  }
  /// Σ_k Σ_i σ over knots 1..N at s_.z.
  [[nodiscard]] double visibilitySum() const {
    double s = 0.0;
    for (int k = 1; k <= n_; ++k) s += vis_.visibilitySum(s_.z[static_cast<std::size_t>(k)].head<kX>());
    return s;
  }
  void keep(Best& best, double visibility) const {
    best.have = true;
    best.visibility = visibility;
    best.z = s_.z;
    best.h = s_.h;
  }

  /// One Ipopt run from s_.z, s_.h (from the last run's multipliers when `warm_multipliers`):
  /// a feasibility run ends at its first feasible iterate, a cost run keeps the most visible
  /// one in `best`; `out_of_time` (may be empty) ends either. Leaves the final iterate in
  /// s_.z, s_.h and counts the run into `st`.
  Ipopt::ApplicationReturnStatus run(Phase phase, int max_iterations, bool warm_multipliers, Best& best,
                                     const std::function<bool()>& out_of_time, TranscriptionStats& st);
  /// Per variable: finite lower bound (1), finite upper bound (2), fixed (4) — what Ipopt's
  /// problem structure depends on beyond the sparsity.
  [[nodiscard]] std::vector<std::uint8_t> boundStructure() const;
  /// The cost phase (see the header) from the feasible s_.z, s_.h; leaves the most visible
  /// feasible iterate there.
  void improveVisibility(const std::function<bool()>& out_of_time, TranscriptionStats& st);

  model::FixedWingDynamics dynamics_;
  TranscriptionOptions options_;
  int n_;
  double radius_;
  core::StateVector inv_scale_;
  detail::HermiteSimpsonModel model_;
  detail::ObstacleModel obstacles_;
  detail::BoundModel bounds_;  ///< the variable bounds: the Ceres backend's soft bounds
  VisibilityCost vis_{{}, VisibilityOptions{}};
  detail::IpoptNlpState s_;
  bool hit_time_cap_ = false;
  /// One application per problem structure (index 1: h fixed, the timing hold), each reusing
  /// its algorithm objects and MUMPS' symbolic analysis after its first run.
  std::array<Ipopt::SmartPtr<Ipopt::IpoptApplication>, 2> apps_;
  std::array<std::vector<std::uint8_t>, 2> app_structure_;  ///< of each application's last full run
  Ipopt::SmartPtr<detail::TranscriptionNlp> nlp_;
};

IpoptTranscription::Impl::Impl(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options)
    : dynamics_(dynamics),
      options_(options),
      n_(options.knots),
      radius_(options.obstacle_radius_m > 0.0 ? options.obstacle_radius_m : dynamics.params().collision_radius_m),
      inv_scale_(options.defect_scale.cwiseInverse()),
      model_(dynamics_, options.knots) {
  options_.validate();
  // Bound violations in the Ceres backend's units: states as the defects, 1 rad/s of surface
  // rate, 0.1 of throttle.
  bounds_.inv_scale.head<kX>() = inv_scale_;
  bounds_.inv_scale.tail<kU>() << 1.0, 1.0, 1.0, 10.0;
  s_.intervals = n_;
  s_.model = &model_;
  s_.obstacles = &obstacles_;
  s_.bounds = &bounds_;
  s_.inv_scale = inv_scale_;
  s_.inv_obstacle_scale = 1.0 / options_.obstacle_scale_m;
  for (int i = 0; i < kX; ++i) s_.x0_fixed[static_cast<std::size_t>(i)] = options_.initial_box[i] <= 0.0;
  s_.z.assign(static_cast<std::size_t>(n_) + 1, KnotVector::Zero());

  // No console journal and no options file (Initialize from an empty stream, not ipopt.opt).
  for (Ipopt::SmartPtr<Ipopt::IpoptApplication>& app : apps_) {
    app = new Ipopt::IpoptApplication(false);
    Ipopt::OptionsList& o = *app->Options();
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("sb", "yes");
    o.SetStringValue("hessian_approximation", "limited-memory");
    o.SetStringValue("linear_solver", "mumps");
    o.SetNumericValue("bound_push", kBoundPush);
    o.SetNumericValue("bound_frac", kBoundPush);
    // No value-dependent permutation or scaling in MUMPS' analysis: the analysis is reused
    // from run to run (below), and with values in it a solve would depend on the problems
    // solved before it.
    o.SetIntegerValue("mumps_permuting_scaling", 0);
    o.SetIntegerValue("mumps_scaling", 0);
    std::istringstream no_options_file;
    if (app->Initialize(no_options_file) != Ipopt::Solve_Succeeded) {
      throw core::ConfigError("transcription options: solver ipopt: Ipopt failed to initialise");
    }
  }
  nlp_ = new detail::TranscriptionNlp(s_);
}

Ipopt::ApplicationReturnStatus IpoptTranscription::Impl::run(Phase phase, int max_iterations, bool warm_multipliers,
                                                             Best& best, const std::function<bool()>& out_of_time,
                                                             TranscriptionStats& st) {
  int iterations = 0;
  s_.cost = phase == Phase::kCost ? &vis_ : nullptr;
  s_.use_multipliers = warm_multipliers && s_.have_multipliers;
  s_.have_multipliers = false;
  s_.on_iterate = [&](int iteration, bool have_iterate) {
    iterations = iteration;
    if (have_iterate && feasible(measure())) {
      if (phase == Phase::kFeasibility) {
        keep(best, 0.0);
        return false;  // the first feasible iterate ends the run (the Ceres backend's FeasibleStop)
      }
      const double v = visibilitySum();
      if (!best.have || v > best.visibility) keep(best, v);
    }
    if (out_of_time && out_of_time()) {
      hit_time_cap_ = true;
      return false;
    }
    return true;
  };
  const std::size_t a = s_.h_lower == s_.h_upper ? 1 : 0;
  Ipopt::OptionsList& o = *apps_[a]->Options();
  o.SetIntegerValue("max_iter", max_iterations);
  if (phase == Phase::kFeasibility) {
    // Monotone μ from kFeasibilityMuInit: the feasibility run ends at its first feasible
    // iterate, and with a larger barrier that iterate sits toward the middle of every box
    // (faster plans than the seed's, which collided more in flight; docs/benchmarks.md).
    // With the zero objective the least-squares multiplier estimate is zero: skip its solve.
    o.SetStringValue("mu_strategy", "monotone");
    o.SetNumericValue("mu_init", kFeasibilityMuInit);
    // Ipopt still reads the oracle with the monotone rule (its restoration phase, presumably:
    // results change with it); probing is the cheaper one and the one measured in flight.
    o.SetStringValue("mu_oracle", "probing");
    o.SetNumericValue("constr_mult_init_max", 0.0);
    o.SetStringValue("warm_start_init_point", "no");
  } else {
    // Monotone μ from Ipopt's default 0.1, with the feasibility run's multipliers: the
    // adaptive rule re-centred the iterate and the cost gained little (docs/benchmarks.md).
    o.SetStringValue("mu_strategy", "monotone");
    o.SetNumericValue("mu_init", 0.1);
    o.SetNumericValue("constr_mult_init_max", 1e3);  // Ipopt's default
    o.SetStringValue("warm_start_init_point", s_.use_multipliers ? "yes" : "no");
  }
  const Ipopt::SmartPtr<Ipopt::TNLP> tnlp(Ipopt::GetRawPtr(nlp_));
  Ipopt::ApplicationReturnStatus status;
  std::vector<std::uint8_t> structure = boundStructure();
  if (structure == app_structure_[a]) {
    // The same fixed variables and finite bounds as the application's last full run (and the
    // same sparsity, always): keep its algorithm objects and MUMPS' symbolic analysis.
    status = apps_[a]->ReOptimizeTNLP(tnlp);
  } else {
    o.SetStringValue("warm_start_same_structure", "no");
    status = apps_[a]->OptimizeTNLP(tnlp);
    o.SetStringValue("warm_start_same_structure", "yes");
    app_structure_[a] = std::move(structure);
  }
  s_.on_iterate = nullptr;
  st.iterations += iterations;
  ++st.al_rounds;
  return status;
}

std::vector<std::uint8_t> IpoptTranscription::Impl::boundStructure() const {
  constexpr double kInf = 1e19;  // Ipopt's nlp_{lower,upper}_bound_inf
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(s_.numVariables()));
  const auto code = [](double lo, double hi) {
    if (lo == hi) return std::uint8_t{4};
    return static_cast<std::uint8_t>((lo > -kInf ? 1 : 0) | (hi < kInf ? 2 : 0));
  };
  for (int k = 0; k <= n_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    for (int i = 0; i < detail::kZ; ++i) {
      const bool held = k == 0 && i < kX && s_.x0_fixed[static_cast<std::size_t>(i)];
      out.push_back(held ? std::uint8_t{4} : code(bounds_.lower[kk][i], bounds_.upper[kk][i]));
    }
  }
  out.push_back(code(s_.h_lower, s_.h_upper));
  return out;
}

void IpoptTranscription::Impl::improveVisibility(const std::function<bool()>& out_of_time, TranscriptionStats& st) {
  Best best;
  keep(best, visibilitySum());  // the first feasible iterate
  st.visibility_first_feasible = best.visibility;
  // The timing hold: h fixed, each knot's forward speed within the band around the first
  // feasible iterate's (variable bounds, so the feasibility checks respect them too).
  const double band = options_.visibility.speed_band_mps;
  const std::vector<KnotVector> lower = bounds_.lower, upper = bounds_.upper;
  if (band > 0.0) {
    s_.h_lower = s_.h_upper = s_.h;
    constexpr int kVx = core::sx::kVel;
    for (int k = 1; k <= n_; ++k) {
      const auto i = static_cast<std::size_t>(k);
      bounds_.lower[i][kVx] = std::max(lower[i][kVx], s_.z[i][kVx] - band);
      bounds_.upper[i][kVx] = std::min(upper[i][kVx], s_.z[i][kVx] + band);
    }
  }
  const int before = st.iterations;
  (void)run(Phase::kCost, options_.visibility.max_iterations, true, best, out_of_time, st);
  st.visibility_iterations = st.iterations - before;
  // Restoration: the zero-cost problem from the cost run's last iterate to its first feasible
  // iterate, weighed like the others (as the Ceres backend's restorations).
  if (!hit_time_cap_ && !feasible(measure())) {
    Best restored;
    (void)run(Phase::kFeasibility, options_.max_iterations, false, restored, out_of_time, st);
    if (restored.have) {
      s_.z = restored.z;
      s_.h = restored.h;
      const double v = visibilitySum();
      if (v > best.visibility) keep(best, v);
    }
  }
  bounds_.lower = lower;
  bounds_.upper = upper;
  s_.h_lower = options_.h_min_s;
  s_.h_upper = options_.h_max_s;
  s_.z = best.z;
  s_.h = best.h;
}

TranscriptionResult IpoptTranscription::Impl::solve(const TranscriptionProblem& problem,
                                                    const core::Trajectory* warm_start, const core::WallClock* clock) {
  const core::TimeNs t0_ns = clock != nullptr ? clock->nowNs() : 0;
  TranscriptionResult result;
  TranscriptionStats& st = result.stats;
  // Only with a clock: the caps and the solve time; without one, iteration caps alone.
  const double cap_ms = solveCapMs(options_, problem);
  const bool capped = clock != nullptr && cap_ms > 0.0;
  const auto elapsedMs = [&] { return clock != nullptr ? core::msSince(*clock, t0_ns) : 0.0; };

  obstacles_.field = problem.field;
  obstacles_.radius_m = radius_;
  obstacles_.z_low_m = options_.floor_m + radius_;
  obstacles_.z_high_m = options_.ceiling_m - radius_;
  // The Ceres backend's bounds and seeds.
  detail::SeedContext ctx{dynamics_, options_, n_, obstacles_.z_low_m, obstacles_.z_high_m};
  detail::Bounds bounds;
  core::StateVector x_final;
  if (!detail::prepareSolve(ctx, problem, x_final, bounds, st.message)) {
    st.solve_ms = elapsedMs();
    return result;
  }
  bounds_.lower = bounds.soft_lower;
  bounds_.upper = bounds.soft_upper;
  s_.h_lower = options_.h_min_s;
  s_.h_upper = options_.h_max_s;
  s_.x_initial = problem.x_initial;
  s_.have_multipliers = false;
  const bool warm =
      options_.warm_start && warm_start != nullptr && warm_start->x.size() >= 2 && warm_start->h_s > 0.0;
  st.warm_started = warm;
  if (warm) {
    detail::warmSeed(ctx, *warm_start, problem, x_final, s_.z, s_.h);
  } else {
    detail::coldSeed(ctx, problem, x_final, s_.z, s_.h);
  }
  detail::clampToBounds(bounds, s_.z);
  for (int i = 0; i < kX; ++i) {
    if (s_.x0_fixed[static_cast<std::size_t>(i)]) s_.z.front()[i] = problem.x_initial[i];  // held, bit-exact
  }

  hit_time_cap_ = false;
  Ipopt::ApplicationReturnStatus status = Ipopt::Solve_Succeeded;
  detail::ConstraintMeasure m = measure();
  if (!feasible(m)) {
    if (capped && elapsedMs() >= cap_ms) {
      hit_time_cap_ = true;  // before the first run, as the Ceres backend's rounds
    } else {
      std::function<bool()> out_of_time;
      if (capped) out_of_time = [&] { return elapsedMs() >= cap_ms; };
      Best first;
      status = run(Phase::kFeasibility, options_.al_rounds * options_.max_iterations, false, first, out_of_time, st);
      if (first.have) {  // Ipopt's final iterate is this one; take it bit for bit
        s_.z = first.z;
        s_.h = first.h;
      }
      m = measure();
    }
  }

  if (options_.visibility.enabled) {
    vis_ = VisibilityCost(problem.features_W, options_.visibility);  // keeps the first max_features
    st.features = vis_.numResiduals();
    if (feasible(m) && st.features > 0 && options_.visibility.max_iterations > 0 && !hit_time_cap_) {
      // With a clock: the solve's cap and the cost phase's own (visibility.max_ms from here).
      const double phase_start_ms = elapsedMs();
      const bool vis_capped = clock != nullptr && options_.visibility.max_ms > 0.0;
      std::function<bool()> out_of_time;
      if (capped || vis_capped) {
        out_of_time = [&, phase_start_ms] {
          const double now = elapsedMs();
          return (capped && now >= cap_ms) ||
                 (vis_capped && now - phase_start_ms >= options_.visibility.max_ms);
        };
      }
      improveVisibility(out_of_time, st);
      m = measure();
    }
    st.visibility = visibilitySum();
  }
  st.hit_time_cap = hit_time_cap_;

  // The result: the last iterate with xdot = f(x_k, u_k) (measure() evaluated the model there).
  core::Trajectory& traj = result.trajectory;
  traj.t_start_ns = problem.t_start_ns;
  traj.h_s = s_.h;
  traj.x.resize(static_cast<std::size_t>(n_) + 1);
  traj.u.resize(static_cast<std::size_t>(n_) + 1);
  traj.xdot.resize(static_cast<std::size_t>(n_) + 1);
  for (int k = 0; k <= n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    traj.x[i] = s_.z[i].head<kX>();
    traj.u[i] = s_.z[i].tail<kU>();
    traj.xdot[i] = model_.knot(k).f;
  }
  result.feasible = feasible(m);
  traj.feasible = result.feasible;
  st.max_defect = m.max_defect;
  st.max_violation_m = m.max_violation_m;
  st.max_bound = m.max_bound;
  st.h_s = s_.h;
  if (!result.feasible) {
    std::ostringstream os;
    os << "infeasible after " << st.al_rounds << " Ipopt runs / " << st.iterations << " iterations ("
       << statusName(status) << "): max scaled defect " << m.max_defect << " (tol " << options_.defect_tolerance
       << "), bounds " << m.max_bound << ", max violation " << m.max_violation_m << " m (tol "
       << options_.obstacle_tolerance_m << ")" << (st.hit_time_cap ? ", time cap hit" : "");
    st.message = os.str();
  }
  st.solve_ms = elapsedMs();
  return result;
}

IpoptTranscription::IpoptTranscription(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options)
    : impl_(std::make_unique<Impl>(dynamics, options)) {}

IpoptTranscription::~IpoptTranscription() = default;

TranscriptionResult IpoptTranscription::solve(const TranscriptionProblem& problem, const core::Trajectory* warm_start,
                                              const core::WallClock* clock) {
  return impl_->solve(problem, warm_start, clock);
}

double IpoptTranscription::obstacleRadius() const noexcept { return impl_->radius(); }

const TranscriptionOptions& IpoptTranscription::options() const noexcept { return impl_->options(); }

}  // namespace aerobat::planning
