#include "aerobat/estimation/chi_squared.hpp"

#include <cmath>
#include <limits>

namespace aerobat::estimation {
namespace {

/// Regularised lower incomplete gamma P(a, x).
double gammaP(double a, double x) noexcept {
  if (x <= 0.0) return 0.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = e^-x x^a / Gamma(a+1) * sum x^n / ((a+1)...(a+n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double chiSquaredCdf(double x, int dof) noexcept { return gammaP(0.5 * dof, 0.5 * x); }

double chiSquaredQuantile(double p, int dof) noexcept {
  if (!(p > 0.0 && p < 1.0) || dof < 1) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = dof + 10.0 * std::sqrt(2.0 * dof) + 50.0;
  while (chiSquaredCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquaredCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquaredTable::ChiSquaredTable(double confidence, int max_dof) : confidence_(confidence) {
  table_.reserve(static_cast<std::size_t>(max_dof));
  for (int k = 1; k <= max_dof; ++k) table_.push_back(chiSquaredQuantile(confidence, k));
}

double ChiSquaredTable::operator()(int dof) const noexcept {
  if (dof >= 1 && dof <= static_cast<int>(table_.size())) return table_[static_cast<std::size_t>(dof - 1)];
  return chiSquaredQuantile(confidence_, dof);
}

}  // namespace aerobat::estimation
