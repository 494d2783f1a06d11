#pragma once
/// \file imu_propagator.hpp
/// IMU propagation of S-UKF-LG (thesis §5.2.1.2).
///
/// Mean: classical RK4 of eq. 5.3 (quaternion attitude, renormalised) over each interval
/// between IMU samples, with the measurements interpolated linearly inside it.
///
/// Covariance: the closed-form linearisation of the right-invariant error (eq. 5.7-5.10),
///   d/dt phi = -R db_g - R n_g
///   d/dt nu  = [g]x phi - [v]x R db_g - R db_a - [v]x R n_g - R n_a
///   d/dt rho = nu - [p]x R db_g - [p]x R n_g,           d/dt db = n_b,
/// Phi = expm(int F dt) (F averaged over the interval; F^4 = 0, so the cubic series is the exact
/// exponential of that average), Q_n by the trapezoid rule on eq. 5.9. The UKF-LG paper
/// (Brossard et al. 2018) propagates the same way: for this error the navigation block of F is
/// constant (the "log-linear" property), so sigma points would reproduce the linear map up to
/// the bias terms and cost 2n+1 RK4 runs per sample for nothing.
///
/// Noise: the sigmas are per sample (sim::ImuOptions semantics), so the white-noise density
/// over an interval of the sample spacing dt_s is sigma^2 dt_s (variance sigma^2 dt_s^2 added to
/// the integrated velocity per sample).

#include <Eigen/Core>

#include "aerobat/core/time.hpp"
#include "aerobat/estimation/estimator_options.hpp"
#include "aerobat/estimation/filter_state.hpp"

namespace aerobat::estimation {

/// An IMU measurement at t_ns (possibly interpolated).
struct ImuMeasurement {
  core::TimeNs t_ns = 0;
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();
};

/// Linear interpolation of two measurements at t (t0 <= t <= t1; outside: clamped).
[[nodiscard]] ImuMeasurement interpolate(const ImuMeasurement& a, const ImuMeasurement& b, core::TimeNs t) noexcept;

class ImuPropagator {
 public:
  static constexpr double kGravity = 9.81;  ///< DESIGN.md §3: g_W = (0, 0, -9.81)

  explicit ImuPropagator(const ImuNoiseOptions& noise) noexcept : noise_(noise) {}

  /// Mean only: advance `imu` from m0.t_ns to m1.t_ns (eq. 5.3, RK4).
  static void integrate(ImuState& imu, const ImuMeasurement& m0, const ImuMeasurement& m1) noexcept;

  /// State transition Phi and discrete noise Q of the IMU error over [m0.t, m1.t] around the
  /// trajectory from `before` to `after` (eq. 5.8, 5.9). `sample_dt_s` is the IMU sample spacing
  /// (it sets the noise density, see the file comment).
  void transition(const ImuState& before, const ImuState& after, double sample_dt_s, Matrix15d& Phi,
                  Matrix15d& Q) const noexcept;

  /// Mean and full covariance with clones (eq. 5.10): P_II <- Phi P_II Phi^T + Q, P_IC <- Phi P_IC.
  void propagate(FilterState& state, const ImuMeasurement& m0, const ImuMeasurement& m1,
                 double sample_dt_s) const;
  /// Mean and IMU covariance only (the output path between filter updates).
  void propagate(ImuState& imu, Matrix15d& P, const ImuMeasurement& m0, const ImuMeasurement& m1,
                 double sample_dt_s) const noexcept;

  [[nodiscard]] const ImuNoiseOptions& noise() const noexcept { return noise_; }

 private:
  ImuNoiseOptions noise_;
};

}  // namespace aerobat::estimation
