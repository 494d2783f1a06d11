#include "aerobat/control/tvlqr.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace aerobat::control {

namespace {

template <int N>
Eigen::Matrix<double, N, 1> readWeights(const core::ConfigNode& node, const std::string& key,
                                        const Eigen::Matrix<double, N, 1>& fallback, bool strictly_positive) {
  const std::vector<double> def(fallback.data(), fallback.data() + N);
  const std::vector<double> v = node.getNumbers(key, def, N);
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const bool ok = strictly_positive ? v[i] > 0.0 : v[i] >= 0.0;
    if (!ok || !std::isfinite(v[i])) {
      node.fail(key, strictly_positive ? "weights must be > 0 (R is inverted)" : "weights must be >= 0");
    }
    out[i] = v[i];
  }
  return out;
}

}  // namespace

TvlqrOptions TvlqrOptions::fromConfig(const core::ConfigNode& control) {
  TvlqrOptions o;
  const TvlqrOptions d;
  o.Q_diag = readWeights<core::kStateDim>(control, "Q", d.Q_diag, false);
  o.R_diag = readWeights<core::kInputDim>(control, "R", d.R_diag, true);
  o.Qf_diag = readWeights<core::kStateDim>(control, "Qf", d.Qf_diag, false);
  o.step_s = control.getNumber("riccati_step_s", d.step_s, 1e-4, 0.1);
  o.gain_dt_s = control.getNumber("gain_dt_s", d.gain_dt_s, 1e-3, 1.0);
  return o;
}

void TvlqrOptions::validate() const {
  if (!(Q_diag.minCoeff() >= 0.0) || !Q_diag.allFinite()) throw core::ConfigError("tvlqr: Q weights must be >= 0");
  if (!(Qf_diag.minCoeff() >= 0.0) || !Qf_diag.allFinite()) throw core::ConfigError("tvlqr: Qf weights must be >= 0");
  if (!(R_diag.minCoeff() > 0.0) || !R_diag.allFinite()) throw core::ConfigError("tvlqr: R weights must be > 0");
  if (!(step_s > 0.0) || !(gain_dt_s > 0.0)) throw core::ConfigError("tvlqr: step_s and gain_dt_s must be > 0");
}

std::string TvlqrOptions::describe() const {
  std::ostringstream os;
  const Eigen::IOFormat row(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
  os << "tvlqr: Q " << Q_diag.transpose().format(row) << ", R " << R_diag.transpose().format(row) << ", Qf "
     << Qf_diag.transpose().format(row) << ", RK4 step " << step_s << " s, gains every " << gain_dt_s << " s\n";
  return os.str();
}

TvlqrSolver::TvlqrSolver(const TvlqrOptions& options) : options_(options) {
  options_.validate();
  Q_ = options_.Q_diag.asDiagonal();
  Qf_ = options_.Qf_diag.asDiagonal();
  R_inv_ = options_.R_diag.cwiseInverse().asDiagonal();
}

TvlqrResult TvlqrSolver::solve(const core::Trajectory& nominal, const Linearization& linearize,
                               std::uint64_t seq) const {
  TvlqrResult out;
  const double T = nominal.durationS();
  if (nominal.x.size() < 2 || !(T > 0.0) || nominal.xdot.size() != nominal.x.size() ||
      nominal.u.size() != nominal.x.size()) {
    return out;
  }
  // Gain grid and RK4 grid both divide T exactly, so the samples land on the nominal's ends.
  const int samples = std::max(1, static_cast<int>(std::ceil(T / options_.gain_dt_s - 1e-9)));
  const double gain_dt = T / samples;
  const int substeps = std::max(1, static_cast<int>(std::ceil(gain_dt / options_.step_s - 1e-9)));
  const double dt = gain_dt / substeps;

  StateMatrix A_end, A_mid, A_start;
  InputMatrix B_end, B_mid, B_start;
  const auto linearizeAt = [&](double t_s, StateMatrix& A, InputMatrix& B) {
    const core::TimeNs t_ns = nominal.t_start_ns + core::secondsToNs(t_s);
    linearize(nominal.stateAt(t_ns), nominal.inputAt(t_ns), A, B);
    ++out.stats.linearizations;
  };

  TvlqrPolicy& policy = out.policy;
  policy.gains.assign(static_cast<std::size_t>(samples) + 1, GainMatrix::Zero());
  StateMatrix S = Qf_;
  linearizeAt(T, A_end, B_end);
  policy.gains.back() = riccatiGain<core::kStateDim, core::kInputDim>(S, B_end, R_inv_);
  for (int i = samples - 1; i >= 0; --i) {
    for (int j = substeps - 1; j >= 0; --j) {
      const double t_start = i * gain_dt + j * dt;
      linearizeAt(t_start + 0.5 * dt, A_mid, B_mid);
      linearizeAt(t_start, A_start, B_start);
      S = riccatiStepBackward<core::kStateDim, core::kInputDim>(S, dt, A_end, B_end, A_mid, B_mid, A_start, B_start,
                                                                R_inv_, Q_);
      ++out.stats.steps;
      A_end = A_start;
      B_end = B_start;
    }
    if (!S.allFinite()) return out;
    policy.gains[static_cast<std::size_t>(i)] = riccatiGain<core::kStateDim, core::kInputDim>(S, B_end, R_inv_);
  }
  for (const GainMatrix& K : policy.gains) out.stats.max_gain = std::max(out.stats.max_gain, K.cwiseAbs().maxCoeff());
  policy.nominal = nominal;
  policy.t_gain_start_ns = nominal.t_start_ns;
  policy.gain_dt_s = gain_dt;
  policy.seq = seq;
  out.ok = true;
  return out;
}

}  // namespace aerobat::control
