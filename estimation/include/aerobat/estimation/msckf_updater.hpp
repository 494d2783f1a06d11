#pragma once
/// \file msckf_updater.hpp
/// The S-UKF-LG measurement update (thesis §5.2.1.3, eq. 5.12-5.15; Brossard, Bonnabel &
/// Barrau 2018; Mourikis & Roumeliotis 2007).
///
/// Per feature track (observations in m clones, 4 pixel coordinates each):
///  1. triangulate p_f over the clone poses, both cameras (feature_triangulator.hpp);
///  2. UKF-LG statistical linearisation of h(clone) = [u_l, v_l, u_r, v_r] per observation:
///     sigma points xi = +-c L_k (L L^T = the clone's 6x6 covariance block, c = alpha sqrt(6+kappa)),
///     retracted on SE(3) (exp(xi) * clone), pushed through the gimbal camera model with p_f
///     fixed; Jacobian H = P_xy^T P^-1 = D L^-1 / (2c), D = [y(+c L_k) - y(-c L_k)]_k (the
///     symmetric sigma-point weights cancel); prediction y = h(clone) at the mean (see the
///     .cpp for why not the sigma-point mean).
///     One clone block at a time is exact, not an approximation: for a function of one clone,
///     the statistical linear regression on the joint Gaussian has zero coefficients on the
///     other blocks (Stein's lemma), so the 6-dof transform gives the joint answer at 13 instead
///     of 2n+1 sigma points. The spread matters: a clone's covariance is dominated by the
///     unobservable global position and yaw, so a spread of ~sqrt(6) sigma averages the
///     projection's slope over tens of centimetres, and that averaged slope no longer cancels
///     exactly against H_p in step 3 -- the unobservable directions leak into the update and the
///     filter becomes overconfident. Hence the small default alpha (UpdaterOptions::ukf_alpha);
///  3. H_p = J [R_L^T; R_R^T] analytically (eq. 5.12); residual r = y - y_ukf; projection onto
///     the left null space A of H_p (eq. 5.13): 4m - 3 rows, noise unchanged. Done implicitly
///     through Q_f, the thin Householder Q of H_p (A A^T = I - Q_f Q_f^T), which keeps H_x
///     block-diagonal and the per-feature cost well below forming A^T H_x (docs/benchmarks.md);
///  4. chi^2 gate at `chi2_confidence` on 4m - 3 degrees of freedom with S = A^T C A,
///     C = H_x P H_x^T + sigma^2 I, evaluated as r^T (C^-1 - C^-1 H_p (H_p^T C^-1 H_p)^-1 H_p^T C^-1) r.
/// The accepted features are stacked and the Kalman update (eq. 5.14-5.15) applied in one go.
/// With R = sigma^2 I the stacked update needs only n x n algebra, whatever the number of rows:
///   M = H^T H, b = H^T r, Z = (P M + sigma^2 I)^-1 P,  dx = Z^T b,  P+ = sigma^2 Z^T,
/// identical to K = P H^T S^-1, P+ = (I - K H) P (push-through identity; P may be singular, as
/// it is right after an augmentation). The state is then retracted on the groups: chi <- exp(dx) chi.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aerobat/estimation/chi_squared.hpp"
#include "aerobat/estimation/estimator_options.hpp"
#include "aerobat/estimation/feature_database.hpp"
#include "aerobat/estimation/feature_triangulator.hpp"
#include "aerobat/estimation/filter_state.hpp"
#include "aerobat/estimation/stereo_camera_model.hpp"

namespace aerobat::estimation {

/// What one update did.
struct UpdateStats {
  int candidates = 0;            ///< tracks handed in
  int too_short = 0;             ///< fewer than min_track_length observations in the window
  int triangulation_failed = 0;
  int projection_failed = 0;     ///< a sigma point put the feature behind a camera
  int gated = 0;                 ///< rejected by the chi^2 test
  int used = 0;
  int residual_rows = 0;         ///< stacked rows after null-space projection
  double nis_sum = 0.0;          ///< sum of r^T S^-1 r over the used features (consistency check)
  int nis_dof = 0;               ///< sum of their degrees of freedom
};

class MsckfUpdater {
 public:
  /// `max_clones` sizes the chi^2 table (4 * max_clones - 3 degrees of freedom at most).
  MsckfUpdater(const UpdaterOptions& options, int max_clones);

  /// Update `state` with `tracks`; the ids of the tracks used are appended to `used_ids`.
  UpdateStats update(FilterState& state, const std::vector<FeatureTrack>& tracks, const StereoCameraModel& model,
                     std::vector<std::int64_t>& used_ids);

  /// The UKF-LG statistical linearisation of step 2 for one observation: predicted
  /// measurement [u_l, v_l, u_r, v_r] and Jacobian w.r.t. the clone's [phi, rho] error, with
  /// sigma points from the clone covariance `P_clone`. False if P_clone is not positive
  /// definite or a sigma point puts p_f behind the camera.
  [[nodiscard]] bool linearizeObservation(const CameraClone& clone, const Eigen::Matrix<double, 6, 6>& P_clone,
                                          const Eigen::Vector3d& p_f, const StereoCameraModel& model,
                                          Eigen::Vector4d& y_mean, Eigen::Matrix<double, 4, 6>& H) const;

  [[nodiscard]] const UpdaterOptions& options() const noexcept { return options_; }
  /// Sigma-point spread c (xi = +-c L_k).
  [[nodiscard]] double spread() const noexcept { return spread_; }

 private:
  /// One feature's linearised residual over the clones it was seen in (projection implicit).
  struct Residual {
    std::vector<int> clones;                          ///< clone indices, one per observation
    std::vector<Eigen::Matrix<double, 4, 6>> H;       ///< per observation: d y / d clone error
    Eigen::VectorXd r;                                ///< 4m: y - h
    Eigen::MatrixXd Qf;                               ///< 4m x 3, orthonormal basis of range(H_p)
    int dof = 0;                                      ///< 4m - 3
    double nis = 0.0;
  };
  enum class Outcome { kOk, kTooShort, kTriangulation, kProjection, kGated };

  Outcome linearise(const FilterState& state, const FeatureTrack& track, const StereoCameraModel& model,
                    Residual& out);
  /// Unscented mean and Jacobian of one observation from the clone's covariance factor L;
  /// false if a sigma point fails to project.
  bool unscented(const CameraClone& clone, const Eigen::Matrix<double, 6, 6>& L, const Eigen::Vector3d& p_f,
                 const StereoCameraModel& model, Eigen::Vector4d& y_mean, Eigen::Matrix<double, 4, 6>& H) const;
  /// The chi^2 test of step 4; sets res.nis.
  bool gate(const FilterState& state, const Eigen::MatrixXd& Hf, Residual& res) const;
  /// Add a feature's H_o^T H_o and H_o^T r_o to the stacked normal matrices (clone block).
  static void accumulate(const Residual& res, Eigen::MatrixXd& M, Eigen::VectorXd& b);
  /// The stacked Kalman update (eq. 5.14-5.15) from M = sum H^T H and b = sum H^T r.
  void applyUpdate(FilterState& state, const Eigen::MatrixXd& M, const Eigen::VectorXd& b) const;
  /// Cholesky factor of clone `index`'s covariance block (cached per update).
  const Eigen::Matrix<double, 6, 6>* cloneFactor(const FilterState& state, int index);

  UpdaterOptions options_;
  TriangulationOptions triangulation_;
  ChiSquaredTable chi2_;
  double spread_ = 1.0;      ///< c = sqrt(n + lambda)
  std::vector<Eigen::Matrix<double, 6, 6>> factors_;
  std::vector<char> factor_state_;  ///< 0 not computed, 1 ok, 2 failed
};

}  // namespace aerobat::estimation
