#pragma once
/// \file visibility_cost.hpp
/// The perception-aware visibility term of the direct transcription (thesis §5.1, eq. 5.1–5.2,
/// after Frey, Steiner and How 2019), templated on the scalar so ceres::Jet differentiates it.
///
///   σ(x, l) = ½ (cos(aθ) + 1) for θ < θ_max, else 0,  a = π / θ_max,
///
/// θ the angle between the left camera's optical axis ê and the bearing c_r from the camera to
/// feature l. The stereo rig is gimballed (thesis §3.2.2, camera_rig.hpp): the left camera sits
/// at the vehicle position, level, looking along the yaw, so ê = (cos ψ, sin ψ, 0) and σ
/// depends on a knot's position r_W and yaw ψ only.
///
/// θ = atan2(‖c_r × ê‖, c_r · ê), not the thesis' acos(c_r·ê / ‖c_r‖), whose derivative is
/// 0·∞ at θ = 0 and which loses half its digits near 0. At θ = 0 exactly (‖c_r × ê‖ = 0) the
/// gradient is taken as zero, which is the true gradient of σ there (σ ≈ 1 − a²θ²/4) and the
/// central difference of r.
///
/// Least-squares form with the same optimum (Ceres minimises ½Σr²):
///   r = √(2w) sin(aθ/2) for θ < θ_max, else √(2w);   ½ r² = w (1 − σ),
/// so ½Σr² = const − w Σσ. r is continuous and C¹ at θ_max (its slope (a/2)cos(π/2) = 0).
///
/// A feature closer than kMinFeatureRangeM to the camera has no bearing; it counts as unseen:
/// σ = 0, r = √(2w), zero gradient (finite everywhere).

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/planning/visibility_options.hpp"

namespace ceres {
class CostFunction;
}

namespace aerobat::planning {

/// Features nearer the camera than this (m) have no defined bearing and count as unseen.
inline constexpr double kMinFeatureRangeM = 1e-3;

/// θ_max, a = π/θ_max and √(2w) of one configured cost.
struct VisibilityShape {
  double theta_max_rad = 0.75;
  double a = std::numbers::pi / 0.75;
  double sqrt_2w = std::sqrt(2.0);

  static VisibilityShape from(const VisibilityOptions& o) noexcept {
    return {o.theta_max_rad, std::numbers::pi / o.theta_max_rad, std::sqrt(2.0 * o.weight)};
  }
};

/// θ ∈ [0, π] between the optical axis (cos ψ, sin ψ, 0) of a camera at p_CinW and the bearing
/// to l_W. Returns false (θ untouched) when l_W is within kMinFeatureRangeM of the camera.
template <typename T>
bool visibilityAngle(const T* p_CinW, const T& yaw, const Eigen::Vector3d& l_W, T& theta) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T cx = T(l_W.x()) - p_CinW[0];
  const T cy = T(l_W.y()) - p_CinW[1];
  const T cz = T(l_W.z()) - p_CinW[2];
  if (!(cx * cx + cy * cy + cz * cz >= T(kMinFeatureRangeM * kMinFeatureRangeM))) return false;
  const T ex = cos(yaw);
  const T ey = sin(yaw);
  // c × ê = (−c_z e_y, c_z e_x, c_x e_y − c_y e_x)
  const T cross_z = cx * ey - cy * ex;
  const T cross_sq = cz * cz + cross_z * cross_z;
  const T cross = cross_sq > T(0.0) ? sqrt(cross_sq) : T(0.0);  // √ has no derivative at 0
  theta = atan2(cross, cx * ex + cy * ey);
  return true;
}

/// σ(x, l) of eq. 5.1 for a camera at p_CinW with heading `yaw`.
template <typename T>
T visibility(const T* p_CinW, const T& yaw, const Eigen::Vector3d& l_W, const VisibilityShape& s) {
  using std::cos;
  T theta = T(0.0);
  if (!visibilityAngle(p_CinW, yaw, l_W, theta) || !(theta < T(s.theta_max_rad))) return T(0.0);
  return T(0.5) * (cos(T(s.a) * theta) + T(1.0));
}

/// r with ½r² = w(1 − σ): √(2w) sin(aθ/2) inside the cone, √(2w) outside.
template <typename T>
T visibilityResidual(const T* p_CinW, const T& yaw, const Eigen::Vector3d& l_W, const VisibilityShape& s) {
  using std::sin;
  T theta = T(0.0);
  if (!visibilityAngle(p_CinW, yaw, l_W, theta) || !(theta < T(s.theta_max_rad))) return T(s.sqrt_2w);
  return T(s.sqrt_2w) * sin(T(0.5 * s.a) * theta);
}

/// The visibility residuals of one knot: one residual per feature, over a parameter block
/// that starts with the 16-entry state (the transcription's knot block x_k | u_k, or x_k
/// alone); only r_W (core::sx::kPos) and ψ (core::sx::kEuler + 2) enter. Add one per knot
/// k = 1..N (eq. 5.2); the features are fixed for the solve.
///
/// Thread safety: immutable after construction.
class VisibilityCost {
 public:
  /// Keeps the first options.max_features of `features_W` (the caller orders them, e.g.
  /// newest first). `options` need not be enabled; its weight and θ_max shape the residual.
  VisibilityCost(std::vector<Eigen::Vector3d> features_W, const VisibilityOptions& options);

  [[nodiscard]] int numResiduals() const noexcept { return static_cast<int>(features_W_.size()); }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& features() const noexcept { return features_W_; }
  [[nodiscard]] const VisibilityShape& shape() const noexcept { return shape_; }

  /// Ceres functor: residuals[i] = r(x, l_i).
  template <typename T>
  bool operator()(const T* x, T* residuals) const {
    const T* p = x + core::sx::kPos;
    const T& yaw = x[core::sx::kEuler + 2];
    for (std::size_t i = 0; i < features_W_.size(); ++i) {
      residuals[i] = visibilityResidual(p, yaw, features_W_[i], shape_);
    }
    return true;
  }

  /// Σ_i σ(x, l_i) at one state (what eq. 5.2 maximises per knot; for reports and tests).
  [[nodiscard]] double visibilitySum(const core::StateVector& x) const;

  /// A new ceres::AutoDiffCostFunction of this functor over a block of `block_size` entries
  /// (core::kStateDim or core::kStateDim + core::kInputDim), owned by the caller (or by the
  /// ceres::Problem it is added to). nullptr when there are no features (Ceres refuses blocks
  /// with no residuals): add nothing then. Throws std::invalid_argument for another size.
  [[nodiscard]] static ceres::CostFunction* makeCostFunction(std::vector<Eigen::Vector3d> features_W,
                                                             const VisibilityOptions& options, int block_size);

 private:
  std::vector<Eigen::Vector3d> features_W_;
  VisibilityShape shape_;
};

}  // namespace aerobat::planning
