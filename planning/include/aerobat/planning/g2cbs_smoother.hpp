#pragma once
/// \file g2cbs_smoother.hpp
/// G2 Continuous Cubic Bézier Spiral smoothing (G2CBS) of a polyline (thesis §4.2; Yang &
/// Sukkarieh, "An analytical continuous-curvature path-smoothing algorithm", IEEE T-RO
/// 26(3), 2010). Each corner W1 (between W0 and W2) is replaced by two cubic Bézier spirals
/// that leave the straight segments with zero curvature and meet on the corner's bisector
/// with curvature κ_max and a common tangent, so curvature is continuous along the path.
///
/// Per corner, with u1 = (W0 − W1)/|·|, u2 = (W2 − W1)/|·|, turn angle γ = ∠(W1 − W0, W2 − W1),
/// β = γ/2, and the paper's constants c1 = 7.2364, c2 = 2(√6 − 1)/5, c3 = (c2 + 4)/(c1 + 6),
/// c4 = (c2 + 4)²/(54 c3):
///   d = c4 sin β / (κ_max cos² β),  h = c3 d,  g = c2 c3 d,  k = 6 c3 cos β d / (c2 + 4)
///   B0 = W1 + d u1, B1 = B0 − g u1, B2 = B1 − h u1, B3 = B2 + k u_d   (u_d = (u2 − u1)/|·|)
///   E0 = W1 + d u2, E1 = E0 − g u2, E2 = E1 − h u2, E3 = E2 − k u_d
/// The path runs … → B0 → (spiral B0..B3) → (spiral E3..E0) → E0 → … . All points lie in
/// the plane of W0, W1, W2, so 3D corners are smoothed in their own plane.
///
/// Implementation choices (documented deviations):
/// - With c1 rounded to 7.2364 the paper's k leaves B3 and E3 2·10⁻⁴ d apart along B2E2;
///   we set k = |B2 − W1| cos β, which closes the gap exactly (B3 = E3 on the bisector) and
///   lowers the junction curvature by ~4·10⁻⁴ relative. The peak then sits marginally
///   before the junction (≤ 3·10⁻⁵ above κ(1)) and stays ≤ κ_max; CornerInfo::kappa_peak is
///   the numerically maximised curvature of the spiral, not the closed form.
/// - d is limited to half of each segment shared with another corner and to the whole of the
///   first / last segment, so spirals never overlap. A shrunk d raises the peak curvature
///   to c4 sin β / (d cos² β) > κ_max; CornerInfo reports it.
/// - Turns below SmoothingOptions::straight_angle_rad are left as a (near-)straight join
///   through the waypoint; turns of almost π are clamped just below π.

#include <vector>

#include <Eigen/Core>

#include "aerobat/planning/path_smoothed.hpp"
#include "aerobat/planning/planning_options.hpp"

namespace aerobat::planning {

/// G2CBS constants (Yang & Sukkarieh 2010).
namespace g2cbs {
inline constexpr double kC1 = 7.2364;
inline constexpr double kC2 = 2.0 * (2.449489742783178 - 1.0) / 5.0;  // 2(√6 − 1)/5
inline constexpr double kC3 = (kC2 + 4.0) / (kC1 + 6.0);
inline constexpr double kC4 = (kC2 + 4.0) * (kC2 + 4.0) / (54.0 * kC3);
/// d that gives peak curvature κ_max at a corner of half-angle β.
double designDistance(double beta_rad, double kappa_max) noexcept;
}  // namespace g2cbs

class G2cbsSmoother {
 public:
  explicit G2cbsSmoother(const SmoothingOptions& options) : options_(options) {}

  /// Smooth `waypoints` (p_W, m). Consecutive duplicates (< 1 µm apart) are merged first;
  /// one distinct point gives a point path, two give one line. Pure function of its input.
  [[nodiscard]] SmoothedPath smooth(const std::vector<Eigen::Vector3d>& waypoints) const;

  [[nodiscard]] const SmoothingOptions& options() const noexcept { return options_; }

 private:
  SmoothingOptions options_;
};

}  // namespace aerobat::planning
