#pragma once
/// \file ipopt_transcription_nlp.hpp (internal; the only header with Ipopt includes)
/// The transcription NLP as an Ipopt::TNLP (ipopt_transcription.hpp says what it poses):
/// variables z_k = [x_k; u_k] (k = 0..N) then h; constraints the scaled HS defects (= 0), then
/// wall, floor and ceiling at each collocation point, then the wall at knots 1..N (≥ 0);
/// objective zero or ½Σr² of the visibility residuals. Values and Jacobians come from the
/// HermiteSimpsonModel (Jet autodiff of the dynamics) and the Jet visibility residual.

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include <coin/IpTNLP.hpp>

#include "aerobat/planning/visibility_cost.hpp"
#include "direct_transcription_model.hpp"

namespace aerobat::planning::detail {

/// What one Ipopt run reads and writes: the problem's data (owned by the caller) and the point.
struct IpoptNlpState {
  int intervals = 0;
  HermiteSimpsonModel* model = nullptr;       ///< evaluated at every new point
  const ObstacleModel* obstacles = nullptr;
  const BoundModel* bounds = nullptr;         ///< variable bounds (±max: none)
  core::StateVector inv_scale = core::StateVector::Ones();  ///< defect scaling
  double inv_obstacle_scale = 1.0;
  /// Components of x_0 held at x_initial (Ipopt removes fixed variables from the problem).
  std::array<bool, kX> x0_fixed{};
  core::StateVector x_initial = core::StateVector::Zero();
  double h_lower = 0.0, h_upper = 0.0;
  const VisibilityCost* cost = nullptr;  ///< the objective when set; zero objective otherwise

  /// The starting point of a run; after it, its final iterate (finalize_solution). During a
  /// run, on_iterate sees the current iterate here.
  std::vector<KnotVector> z;
  double h = 0.0;
  /// Multipliers of the last run's final iterate, and whether the next run starts from them.
  std::vector<double> lambda, z_lower, z_upper;
  bool have_multipliers = false;
  bool use_multipliers = false;
  /// Called after every iteration with its number (z, h hold the iterate when `have_iterate`;
  /// not in Ipopt's restoration phase); false ends the run.
  std::function<bool(int iteration, bool have_iterate)> on_iterate;

  [[nodiscard]] int numVariables() const noexcept { return (intervals + 1) * kZ + 1; }
  [[nodiscard]] int numConstraints() const noexcept { return (kX + 4) * intervals; }
};

class TranscriptionNlp final : public Ipopt::TNLP {
 public:
  explicit TranscriptionNlp(IpoptNlpState& state) : s_(state) {}

  /// The point changed behind Ipopt's back (the caller evaluated the model elsewhere).
  void invalidate() noexcept { evaluated_ = Evaluated::kNone; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj,
                         const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities* cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* data,
                             Ipopt::IpoptCalculatedQuantities* cq) override;

 private:
  enum class Evaluated : std::uint8_t { kNone, kValues, kJacobians };

  /// Index of z_k[i] in Ipopt's variable vector; h is the last variable.
  [[nodiscard]] static Ipopt::Index var(int k, int i) noexcept { return static_cast<Ipopt::Index>(k * kZ + i); }
  [[nodiscard]] Ipopt::Index hVar() const noexcept { return var(s_.intervals + 1, 0); }
  void load(const Ipopt::Number* x);
  /// The model evaluated at x (with Jacobians when `jacobians`), reusing the last evaluation
  /// at the same point.
  void evaluateAt(const Ipopt::Number* x, bool new_x, bool jacobians);
  /// ½Σr² over knots 1..N and, when `grad` is given, its gradient added there.
  [[nodiscard]] Ipopt::Number objective(const Ipopt::Number* x, Ipopt::Number* grad) const;
  void structure(Ipopt::Index* rows, Ipopt::Index* cols) const;

  IpoptNlpState& s_;
  Evaluated evaluated_ = Evaluated::kNone;
  std::vector<Ipopt::Number> x_iterate_;  ///< scratch: the current iterate in the TNLP's variables
};

}  // namespace aerobat::planning::detail
