#pragma once
/// \file stats.hpp
/// The sample statistics aerobat reports (summary.json, table.md/json, `monitor`): one
/// definition of each, so a figure is computed the same way wherever it is written. The
/// execution-time percentiles of the tasks come from their histograms instead
/// (middleware/latency_histogram.hpp: fixed memory on the real-time path).

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace aerobat::core {

/// Arithmetic mean of `v`, summed in order (0 for an empty vector).
[[nodiscard]] double mean(const std::vector<double>& v);

/// Median of `v`: the middle value, or the mean of the two middle values (0 for an empty vector).
[[nodiscard]] double median(std::vector<double> v);

/// Percentile q in [0, 1] of `v`, interpolated linearly between the two closest ranks at
/// q·(n − 1) (numpy's default "linear" method); 0 for an empty vector.
[[nodiscard]] double percentile(std::vector<double> v, double q);

/// Percentile q of `v` as one of its own values: the element of rank round(q·(n − 1)), q
/// clamped to [0, 1] (no interpolation, O(n)); NaN for an empty vector.
template <typename T>
[[nodiscard]] double nearestRankPercentile(std::vector<T> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<double>(v[k]);
}

/// The 95 % Wilson score interval of k successes in n trials, [lo, hi] within [0, 1]
/// ({0, 1} for n = 0): E. B. Wilson, "Probable inference, the law of succession, and
/// statistical inference", JASA 22 (1927).
[[nodiscard]] std::pair<double, double> wilsonInterval(long k, long n);

}  // namespace aerobat::core
