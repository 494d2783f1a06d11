#include "aerobat/planning/direct_transcription.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include <ceres/ceres.h>

#include "aerobat/core/rotation.hpp"
#include "direct_transcription_costs.hpp"
#include "direct_transcription_model.hpp"
#include "direct_transcription_seed.hpp"

namespace aerobat::planning {

namespace {

using detail::KnotVector;
using detail::kU;
using detail::kX;
using detail::kZ;

constexpr double kInitialTrustRegionRadius = 1e4;  // Ceres' default
constexpr double kMinCarriedRadius = 1e-6;
constexpr double kStallRatio = 0.5;  // a round that kept more than this of its cost stalled
/// Penalty floor of the visibility rounds: with μ = 1 a unit of visibility gradient moves the
/// scaled defects by O(1), a thousand tolerances; 1e3 keeps a cost round near the constraints.
constexpr double kVisibilityMu = 1e3;
constexpr double kVisibilityMinGain = 1e-6;  // relative Σσ gain below which the cost rounds end

/// Scale of the input bounds' residuals: 1 rad/s of surface rate, 0.1 of throttle.
KnotVector boundInvScale(const core::StateVector& inv_defect_scale) {
  KnotVector w;
  w.head<kX>() = inv_defect_scale;
  w.tail<kU>() << 1.0, 1.0, 1.0, 10.0;
  return w;
}

}  // namespace

class DirectTranscription::Impl final : public ceres::EvaluationCallback {
 public:
  Impl(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options)
      : dynamics_(dynamics),
        options_(options),
        n_(options.knots),
        radius_(options.obstacle_radius_m > 0.0 ? options.obstacle_radius_m : dynamics.params().collision_radius_m),
        model_(dynamics_, options.knots),
        z_(static_cast<std::size_t>(options.knots) + 1, KnotVector::Zero()) {
    options_.validate();
    shared_.model = &model_;
    shared_.obstacles = &obstacles_;
    shared_.bounds = &bounds_;
    shared_.al = &al_;
    shared_.inv_scale = options_.defect_scale.cwiseInverse();
    shared_.inv_obstacle_scale = 1.0 / options_.obstacle_scale_m;
    shared_.hinge_eps = options_.hinge_smoothing;
    if (options_.visibility.enabled) shared_.visibility = &vis_;
    bounds_.inv_scale = boundInvScale(shared_.inv_scale);
    al_.reset(n_, options_.mu_initial);
    buildProblem();
  }

  // Shared evaluation of every residual block at the current point (always recomputed: the
  // double-only pass is cheap next to the autodiff one, and caching on new_evaluation_point
  // would have to track which point the user parameters hold).
  void PrepareForEvaluation(bool evaluate_jacobians, bool /*new_evaluation_point*/) override {
    model_.evaluate(z_, h_, evaluate_jacobians);
  }

  TranscriptionResult solve(const TranscriptionProblem& problem, const core::Trajectory* warm_start,
                            const core::WallClock* clock);

  [[nodiscard]] double radius() const noexcept { return radius_; }
  [[nodiscard]] const TranscriptionOptions& options() const noexcept { return options_; }

 private:
  void buildProblem();
  [[nodiscard]] detail::ConstraintMeasure measure() {
    model_.evaluate(z_, h_, false);
    return detail::measureConstraints(model_, z_, obstacles_, bounds_, shared_.inv_scale);
  }
  [[nodiscard]] bool feasible(const detail::ConstraintMeasure& m) const {
    return m.max_defect <= options_.defect_tolerance && m.max_bound <= options_.defect_tolerance &&
           m.max_violation_m <= options_.obstacle_tolerance_m;
  }
  /// One number for "how infeasible" (scaled units) to decide when μ grows.
  [[nodiscard]] double infeasibility(const detail::ConstraintMeasure& m) const {
    return std::max({m.max_defect, m.max_bound, m.max_violation_m * shared_.inv_obstacle_scale});
  }
  void updateMultipliers();
  /// Σ_k Σ_i σ over knots 1..N at the current parameters.
  [[nodiscard]] double visibilitySum() const {
    double s = 0.0;
    for (int k = 1; k <= n_; ++k) s += vis_.cost.visibilitySum(z_[static_cast<std::size_t>(k)].head<kX>());
    return s;
  }
  /// The visibility rounds (see the header), from a feasible iterate; leaves the best
  /// feasible iterate in z_, h_.
  void improveVisibility(const std::function<double()>& remaining_s, TranscriptionStats& st);
  [[nodiscard]] ceres::Solver::Options solverOptions(double remaining_s);

  /// Ends an LM round as soon as the iterate is feasible.
  class FeasibleStop final : public ceres::IterationCallback {
   public:
    explicit FeasibleStop(Impl* impl) : impl_(impl) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& /*summary*/) override {
      return impl_->feasible(impl_->measure()) ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
    }

   private:
    Impl* impl_;
  };

  /// Keeps the most visible feasible iterate seen (checked after every LM iteration).
  class BestFeasible final : public ceres::IterationCallback {
   public:
    explicit BestFeasible(Impl* impl) : impl_(impl) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& /*summary*/) override {
      offer();
      return ceres::SOLVER_CONTINUE;
    }
    /// Take the current iterate if it is feasible and more visible than the best.
    void offer() {
      if (!impl_->feasible(impl_->measure())) return;
      const double v = impl_->visibilitySum();
      if (have_ && !(v > best_)) return;
      have_ = true;
      best_ = v;
      z_ = impl_->z_;
      h_ = impl_->h_;
    }
    [[nodiscard]] double best() const noexcept { return best_; }
    void restore() const {
      if (!have_) return;
      impl_->z_ = z_;
      impl_->h_ = h_;
    }

   private:
    Impl* impl_;
    bool have_ = false;
    double best_ = 0.0;
    std::vector<KnotVector> z_;
    double h_ = 0.0;
  };

  model::FixedWingDynamics dynamics_;
  TranscriptionOptions options_;
  int n_;
  double radius_;
  detail::HermiteSimpsonModel model_;
  detail::ObstacleModel obstacles_;
  detail::BoundModel bounds_;
  detail::AlState al_;
  detail::Shared shared_;
  detail::VisibilityModel vis_;
  std::vector<KnotVector> z_;  // parameter blocks (never reallocated)
  double h_ = 0.1;             // parameter block
  std::unique_ptr<ceres::Problem> problem_;
};

void DirectTranscription::Impl::buildProblem() {
  ceres::Problem::Options po;
  po.evaluation_callback = this;
  problem_ = std::make_unique<ceres::Problem>(po);
  for (auto& zk : z_) problem_->AddParameterBlock(zk.data(), kZ);
  // Initial-box components of zero width are held fixed (x_0,i = x_i,i exactly) rather than
  // bounded: a projected LM step cannot move a variable boxed in to nothing, and clipping
  // such steps stalls convergence.
  std::vector<int> fixed;
  for (int i = 0; i < kX; ++i) {
    if (options_.initial_box[i] <= 0.0) fixed.push_back(i);
  }
  if (!fixed.empty()) problem_->SetManifold(z_.front().data(), new ceres::SubsetManifold(kZ, fixed));
  problem_->AddParameterBlock(&h_, 1);
  for (int k = 0; k < n_; ++k) {
    double* a = z_[static_cast<std::size_t>(k)].data();
    double* b = z_[static_cast<std::size_t>(k) + 1].data();
    problem_->AddResidualBlock(new detail::DefectCost(&shared_, k), nullptr, a, b, &h_);
    problem_->AddResidualBlock(new detail::CollocationCost(&shared_, k), nullptr, a, b, &h_);
  }
  for (int k = 1; k <= n_; ++k) {
    problem_->AddResidualBlock(new detail::KnotWallCost(&shared_, k), nullptr,
                               z_[static_cast<std::size_t>(k)].data());
  }
  for (int k = 0; k <= n_; ++k) {
    problem_->AddResidualBlock(new detail::BoundCost(&shared_, k), nullptr, z_[static_cast<std::size_t>(k)].data());
  }
  if (shared_.visibility != nullptr) {
    for (int k = 1; k <= n_; ++k) {
      problem_->AddResidualBlock(new detail::VisibilityKnotCost(&shared_, options_.visibility.max_features), nullptr,
                                 z_[static_cast<std::size_t>(k)].data());
    }
  }
}

void DirectTranscription::Impl::improveVisibility(const std::function<double()>& remaining_s,
                                                  TranscriptionStats& st) {
  BestFeasible best(this);
  best.offer();  // the first feasible iterate
  st.visibility_first_feasible = best.best();
  FeasibleStop stop(this);
  al_.reset(n_, std::max(al_.mu, kVisibilityMu));
  double previous = std::numeric_limits<double>::infinity();
  int budget = options_.visibility.max_iterations;
  const auto run = [&](int max_iterations, ceres::IterationCallback* cb) {
    const double time_left = remaining_s();
    if (time_left < 0.0) return -1;
    ceres::Solver::Options so = solverOptions(time_left);
    so.max_num_iterations = max_iterations;
    so.callbacks.push_back(cb);
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem_.get(), &summary);
    // `iterations` counts as the feasibility phase does (Ceres' steps, its initial evaluation
    // included); the cost's budget counts LM iterations proper.
    st.iterations += std::max(0, summary.num_successful_steps) + std::max(0, summary.num_unsuccessful_steps);
    ++st.al_rounds;
    return summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
  };
  // The timing hold (speed_band_mps > 0): h fixed, each knot's forward speed within the band
  // around the first feasible iterate's, as soft bounds like the others (so `feasible` and
  // the restorations respect them).
  const double band = options_.visibility.speed_band_mps;
  const std::vector<KnotVector> lower = bounds_.lower, upper = bounds_.upper;
  if (band > 0.0) {
    problem_->SetParameterBlockConstant(&h_);
    constexpr int kVx = core::sx::kVel;
    for (int k = 1; k <= n_; ++k) {
      const auto i = static_cast<std::size_t>(k);
      bounds_.lower[i][kVx] = std::max(lower[i][kVx], z_[i][kVx] - band);
      bounds_.upper[i][kVx] = std::min(upper[i][kVx], z_[i][kVx] + band);
    }
  }
  while (budget > 0) {
    const double before = best.best();
    vis_.active = true;
    const int used = run(std::min(budget, options_.max_iterations), &best);
    vis_.active = false;
    if (used < 0) break;  // out of time (the cost phase's cap or the solve's)
    budget -= used;
    st.visibility_iterations += used;
    const detail::ConstraintMeasure m = measure();
    if (!feasible(m)) {
      // λ ← λ + μc for the problem with the cost; μ grows when the violation did not fall 4×.
      updateMultipliers();
      const double now = infeasibility(m);
      if (now > 0.25 * previous) al_.mu = std::min(al_.mu * options_.mu_growth, options_.mu_max);
      previous = now;
      // Restoration: the zero-cost problem from here (zero multipliers), to the first feasible
      // iterate, which `best` then weighs.
      const detail::AlState cost_al = al_;
      al_.reset(n_, cost_al.mu);
      const int restored = run(options_.max_iterations, &stop);
      al_ = cost_al;
      if (restored < 0) break;
      best.offer();
    }
    if (used == 0 || !(best.best() > before + kVisibilityMinGain * std::max(1.0, before))) break;
  }
  if (band > 0.0) {
    problem_->SetParameterBlockVariable(&h_);
    bounds_.lower = lower;
    bounds_.upper = upper;
  }
  best.restore();
}

void DirectTranscription::Impl::updateMultipliers() {
  // Constraint values at the current point (measure() just evaluated the model there).
  const double mu = al_.mu;
  const double sc = shared_.inv_obstacle_scale;
  Eigen::Vector2d grad;
  for (int k = 0; k < n_; ++k) {
    const detail::IntervalEval& e = model_.interval(k);
    al_.defect[static_cast<std::size_t>(k)] += mu * e.defect.cwiseProduct(shared_.inv_scale);
    const Eigen::Vector3d p = core::position(e.xc);
    const double g[3] = {obstacles_.wall(p, &grad) * sc, (p.z() - obstacles_.z_low_m) * sc,
                         (obstacles_.z_high_m - p.z()) * sc};
    Eigen::Vector3d& lam = al_.collocation[static_cast<std::size_t>(k)];
    for (int i = 0; i < 3; ++i) lam[i] = std::max(0.0, lam[i] - mu * g[i]);
  }
  for (int k = 1; k <= n_; ++k) {
    const double g = obstacles_.wall(z_[static_cast<std::size_t>(k)].head<3>(), &grad) * sc;
    double& lam = al_.knot_wall[static_cast<std::size_t>(k)];
    lam = std::max(0.0, lam - mu * g);
  }
  for (std::size_t k = 0; k < z_.size(); ++k) {
    const KnotVector& w = bounds_.inv_scale;
    // Bounds at ±max give ±inf slacks: their multipliers stay 0.
    al_.bound_upper[k] = (al_.bound_upper[k] - mu * (bounds_.upper[k] - z_[k]).cwiseProduct(w)).cwiseMax(0.0);
    al_.bound_lower[k] = (al_.bound_lower[k] - mu * (z_[k] - bounds_.lower[k]).cwiseProduct(w)).cwiseMax(0.0);
  }
}

ceres::Solver::Options DirectTranscription::Impl::solverOptions(double remaining_s) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  switch (options_.linear_solver) {
    case TranscriptionLinearSolver::kSparseNormalCholesky:
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
    case TranscriptionLinearSolver::kSparseNormalCholeskyEigen:
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      break;
    case TranscriptionLinearSolver::kDenseNormalCholesky: o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY; break;
    case TranscriptionLinearSolver::kDenseQr: o.linear_solver_type = ceres::DENSE_QR; break;
  }
  o.max_num_iterations = options_.max_iterations;
  // Feasibility (FeasibleStop) and the caps end a round; Ceres' convergence tests only
  // catch a stationary, still infeasible point.
  o.function_tolerance = 1e-10;  // relative cost change: detects a stalled (stationary) round
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.num_threads = 1;  // deterministic, and the machine has 2 shared cores
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.update_state_every_iteration = true;  // FeasibleStop reads the parameter blocks
  // Ceres runs a projected line search after every step of a bounds-constrained problem,
  // which costs a Jacobian evaluation per iteration; the hard bounds are rarely active here
  // (the soft ones are residuals), so plain trust-region steps (projected by Plus) suffice.
  o.max_num_line_search_step_size_iterations = 0;
  if (remaining_s > 0.0) o.max_solver_time_in_seconds = remaining_s;
  return o;
}

TranscriptionResult DirectTranscription::Impl::solve(const TranscriptionProblem& problem,
                                                     const core::Trajectory* warm_start, const core::WallClock* clock) {
  const core::TimeNs t0_ns = clock != nullptr ? clock->nowNs() : 0;
  TranscriptionResult result;
  TranscriptionStats& st = result.stats;
  // Only with a clock: the cap (max_solve_ms > 0) and the solve time; without one, iteration
  // caps alone end the solve and solve_ms stays 0.
  const double cap_ms = solveCapMs(options_, problem);
  const bool capped = clock != nullptr && cap_ms > 0.0;
  const auto elapsedMs = [&] { return clock != nullptr ? core::msSince(*clock, t0_ns) : 0.0; };

  obstacles_.field = problem.field;
  obstacles_.radius_m = radius_;
  obstacles_.z_low_m = options_.floor_m + radius_;
  obstacles_.z_high_m = options_.ceiling_m - radius_;

  detail::SeedContext ctx{dynamics_, options_, n_, obstacles_.z_low_m, obstacles_.z_high_m};
  detail::Bounds bounds;
  core::StateVector x_final;
  if (!detail::prepareSolve(ctx, problem, x_final, bounds, st.message)) {
    st.solve_ms = elapsedMs();
    return result;
  }
  bounds_.lower = bounds.soft_lower;
  bounds_.upper = bounds.soft_upper;
  const bool warm = options_.warm_start && warm_start != nullptr && warm_start->x.size() >= 2 &&
                    warm_start->h_s > 0.0;
  st.warm_started = warm;
  if (warm) {
    detail::warmSeed(ctx, *warm_start, problem, x_final, z_, h_);
  } else {
    detail::coldSeed(ctx, problem, x_final, z_, h_);
  }
  detail::clampToBounds(bounds, z_);
  for (int i = 0; i < kX; ++i) {
    if (options_.initial_box[i] <= 0.0) z_.front()[i] = problem.x_initial[i];  // held fixed, bit-exact
  }
  for (int k = 0; k <= n_; ++k) {
    double* block = z_[static_cast<std::size_t>(k)].data();
    for (int i = 0; i < kZ; ++i) {
      problem_->SetParameterLowerBound(block, i, bounds.hard_lower[static_cast<std::size_t>(k)][i]);
      problem_->SetParameterUpperBound(block, i, bounds.hard_upper[static_cast<std::size_t>(k)][i]);
    }
  }
  problem_->SetParameterLowerBound(&h_, 0, options_.h_min_s);
  problem_->SetParameterUpperBound(&h_, 0, options_.h_max_s);

  al_.reset(n_, options_.mu_initial);
  FeasibleStop stop(this);
  detail::ConstraintMeasure m = measure();
  double previous = infeasibility(m);
  // Rounds continue one LM run (trust region carried over). Multipliers and penalty change only
  // when a round stalled (converged or lost momentum) while infeasible: after a round merely
  // cut short by the iteration cap, the first-order update λ += μ c would shift the target
  // of the zero-cost problem to −c instead of 0.
  // Smaller starting radii for warm starts cost iterations (docs/benchmarks.md, solver tuning).
  double radius = kInitialTrustRegionRadius;
  int rounds = options_.al_rounds;  // grows once by near_feasible_rounds (see the options)
  for (int round = 0; round < rounds && !feasible(m); ++round) {
    double remaining_s = 0.0;
    if (capped) {
      remaining_s = (cap_ms - elapsedMs()) * 1e-3;
      if (remaining_s <= 0.0) {
        st.hit_time_cap = true;
        break;
      }
    }
    ceres::Solver::Options so = solverOptions(remaining_s);
    so.initial_trust_region_radius = radius;
    so.callbacks.push_back(&stop);
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem_.get(), &summary);
    // Both counts are -1 when the minimizer never ran (a non-finite seed).
    st.iterations += std::max(0, summary.num_successful_steps) + std::max(0, summary.num_unsuccessful_steps);
    ++st.al_rounds;
    if (round >= options_.al_rounds) ++st.extra_rounds;
    if (!summary.iterations.empty()) {
      radius = std::clamp(summary.iterations.back().trust_region_radius, kMinCarriedRadius, kInitialTrustRegionRadius);
    }
    m = measure();
    if (capped && elapsedMs() >= cap_ms) st.hit_time_cap = true;
    if (feasible(m) || st.hit_time_cap) break;
    const int done = round + 1;
    if (options_.hopeless_infeasibility > 0.0 && done == options_.hopeless_after_rounds && done < rounds &&
        infeasibility(m) > options_.hopeless_infeasibility) {
      st.ended_hopeless = true;
      break;
    }
    if (done == options_.al_rounds && options_.near_feasible_rounds > 0 &&
        infeasibility(m) <= options_.near_feasible_infeasibility) {
      rounds += options_.near_feasible_rounds;
    }
    const bool stalled =
        summary.termination_type == ceres::CONVERGENCE || summary.final_cost > kStallRatio * summary.initial_cost;
    if (!stalled) continue;
    updateMultipliers();
    const double now = infeasibility(m);
    if (now > 0.25 * previous) al_.mu = std::min(al_.mu * options_.mu_growth, options_.mu_max);
    previous = now;
    radius = kInitialTrustRegionRadius;  // a new subproblem
  }

  if (shared_.visibility != nullptr) {
    vis_.cost = VisibilityCost(problem.features_W, options_.visibility);  // keeps the first max_features
    st.features = vis_.cost.numResiduals();
    if (feasible(m) && st.features > 0 && options_.visibility.max_iterations > 0 && !st.hit_time_cap) {
      // With a clock: the solve's cap and the cost phase's own (visibility.max_ms from here).
      const double phase_start_ms = elapsedMs();
      const bool vis_capped = clock != nullptr && options_.visibility.max_ms > 0.0;
      const auto remaining_s = [&]() -> double {
        if (!capped && !vis_capped) return 0.0;  // 0 = no Ceres time limit
        double left_ms = std::numeric_limits<double>::infinity();
        if (capped) left_ms = cap_ms - elapsedMs();
        if (vis_capped) left_ms = std::min(left_ms, options_.visibility.max_ms - (elapsedMs() - phase_start_ms));
        return left_ms > 0.0 ? left_ms * 1e-3 : -1.0;
      };
      improveVisibility(remaining_s, st);
      m = measure();
    }
    st.visibility = visibilitySum();
  }

  // The result: the last iterate with xdot = f(x_k, u_k) (measure() evaluated the model there).
  core::Trajectory& traj = result.trajectory;
  traj.t_start_ns = problem.t_start_ns;
  traj.h_s = h_;
  traj.x.resize(static_cast<std::size_t>(n_) + 1);
  traj.u.resize(static_cast<std::size_t>(n_) + 1);
  traj.xdot.resize(static_cast<std::size_t>(n_) + 1);
  for (int k = 0; k <= n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    traj.x[i] = z_[i].head<kX>();
    traj.u[i] = z_[i].tail<kU>();
    traj.xdot[i] = model_.knot(k).f;
  }
  result.feasible = feasible(m);
  traj.feasible = result.feasible;
  st.max_defect = m.max_defect;
  st.max_violation_m = m.max_violation_m;
  st.max_bound = m.max_bound;
  st.h_s = h_;
  if (!result.feasible) {
    std::ostringstream os;
    os << "infeasible after " << st.al_rounds << " rounds / " << st.iterations << " iterations: max scaled defect "
       << m.max_defect << " (tol " << options_.defect_tolerance << "), bounds " << m.max_bound << ", max violation "
       << m.max_violation_m
       << " m (tol " << options_.obstacle_tolerance_m << ")" << (st.hit_time_cap ? ", time cap hit" : "")
       << (st.ended_hopeless ? ", ended as hopeless" : "");
    st.message = os.str();
  }
  st.solve_ms = elapsedMs();
  return result;
}

DirectTranscription::DirectTranscription(const model::FixedWingDynamics& dynamics, const TranscriptionOptions& options)
    : impl_(std::make_unique<Impl>(dynamics, options)) {}

DirectTranscription::~DirectTranscription() = default;

TranscriptionResult DirectTranscription::solve(const TranscriptionProblem& problem, const core::Trajectory* warm_start,
                                               const core::WallClock* clock) {
  return impl_->solve(problem, warm_start, clock);
}

double DirectTranscription::obstacleRadius() const noexcept { return impl_->radius(); }

const TranscriptionOptions& DirectTranscription::options() const noexcept { return impl_->options(); }

}  // namespace aerobat::planning
