#pragma once
/// \file chi_squared.hpp
/// Chi-squared quantiles for the innovation gate of the MSCKF update (thesis §5.2.1.3), from the
/// regularised incomplete gamma function (series / continued fraction, Numerical Recipes §6.2)
/// inverted by bisection. Precomputed once per degree-of-freedom range, looked up per feature.

#include <vector>

namespace aerobat::estimation {

/// P(X <= x) for X ~ chi^2(dof).
[[nodiscard]] double chiSquaredCdf(double x, int dof) noexcept;
/// x with chiSquaredCdf(x, dof) = p, for 0 < p < 1 and dof >= 1 (relative accuracy ~1e-10).
[[nodiscard]] double chiSquaredQuantile(double p, int dof) noexcept;

/// Quantiles at one confidence for dof = 1..max_dof.
class ChiSquaredTable {
 public:
  ChiSquaredTable() = default;
  ChiSquaredTable(double confidence, int max_dof);
  /// Quantile for `dof` (computed on the fly beyond the table).
  [[nodiscard]] double operator()(int dof) const noexcept;

 private:
  double confidence_ = 0.95;
  std::vector<double> table_;  ///< index dof - 1
};

}  // namespace aerobat::estimation
