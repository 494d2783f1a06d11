#pragma once
/// \file estimator.hpp
/// The estimator interface (agilib-style): feed IMU samples and camera data in time order,
/// ask for the state at time t. Implementations: truth pass-through (in apps, it needs the
/// simulator), IMU dead reckoning (the thesis' baseline, imu_dead_reckoning.hpp) and S-UKF-LG
/// (s_ukf_lg.hpp, thesis §5.2.1).
///
/// Thread safety: an Estimator is a plain algorithm object; every method is called from the one
/// thread that owns it (the `estimation` task).

#include <cstdint>

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/estimation/feature_frame.hpp"

namespace aerobat::estimation {

/// Navigation state: attitude, velocity, position and body rate; plus covariance diagonal.
struct NavState {
  core::TimeNs t_ns = 0;
  Eigen::Matrix3d R_BtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  /// Variances of [attitude (rad²), velocity (m²/s²), position (m²)]; zero when not tracked.
  /// Attitude is the world-frame rotation error R = exp(dtheta) R_est, velocity and position
  /// the plain differences v - v_est, p - p_est.
  Eigen::Matrix<double, 9, 1> cov_diag = Eigen::Matrix<double, 9, 1>::Zero();
  /// The full attitude and position blocks of the same covariance (for the NEES); zero when
  /// not tracked. Output only: reset() reads cov_diag.
  Eigen::Matrix3d cov_attitude = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d cov_position = Eigen::Matrix3d::Zero();
};

/// Write a NavState into the r, euler, v_B, omega_B entries of a 16-state; the actuator entries
/// (deflections, thrust) are left as they are: the controller knows them from its commands.
void writeNavState(const NavState& nav, core::StateVector& x);
/// The NavState part of a 16-state.
[[nodiscard]] NavState navStateFrom(const core::StateVector& x, core::TimeNs t_ns);

/// Is the estimate usable?
enum class EstimatorHealth : std::uint8_t {
  kUninitialised,  ///< reset() has not been called yet
  kOk,
  kDiverged,  ///< sticky until reset(); current() returns the last healthy estimate
};

/// Why an estimator declared itself diverged.
enum class DivergenceReason : std::uint8_t {
  kNone,
  kNonFiniteState,         ///< NaN / inf in the mean or the covariance (e.g. a NaN IMU sample)
  kCovarianceNotPositive,  ///< covariance lost positive semi-definiteness
  kCovarianceExploded,     ///< position standard deviation above the configured limit
};

[[nodiscard]] const char* healthName(EstimatorHealth h) noexcept;
[[nodiscard]] const char* reasonName(DivergenceReason r) noexcept;

/// Health of an estimator; the estimation task turns a change to kDiverged into an event.
struct EstimatorStatus {
  EstimatorHealth health = EstimatorHealth::kUninitialised;
  DivergenceReason reason = DivergenceReason::kNone;
  core::TimeNs t_diverged_ns = 0;  ///< sample time at which divergence was detected
  std::uint64_t divergences = 0;   ///< divergences detected since construction (not cleared by reset)
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Start from a known state (the mission's initial state, as the thesis does). A non-zero
  /// `initial.cov_diag` sets the initial uncertainty; zero entries take the implementation's
  /// defaults. Clears a divergence.
  virtual void reset(const NavState& initial) = 0;
  /// Feed one IMU sample; samples arrive in time order.
  virtual void addImu(const core::ImuSample& sample) = 0;
  /// Feed one rectified stereo frame (runs the image front end). Frames arrive in time order;
  /// a frame newer than the last IMU sample is kept until the IMU has caught up. Default: ignored.
  virtual void addFrame(const core::StereoFrame& frame) { (void)frame; }
  /// Feed stereo observations with persistent ids (the landmark camera, see feature_frame.hpp,
  /// or an external front end). Same ordering rules as addFrame. Default: ignored.
  virtual void addLandmarks(const FeatureFrame& frame) { (void)frame; }
  /// Current estimate (at the time of the last IMU sample).
  [[nodiscard]] virtual NavState current() const = 0;
  /// Estimate at time t: from the last filter update, propagated with the buffered IMU samples
  /// (held constant beyond the last one). Default: current().
  [[nodiscard]] virtual NavState stateAt(core::TimeNs t_ns) const {
    (void)t_ns;
    return current();
  }
  /// The features of the newest frame fed (addFrame after the image front end, or
  /// addLandmarks), for the perception figures and the visibility cost; null before the first
  /// or for estimators that use no camera. Valid until the next call that feeds a frame.
  [[nodiscard]] virtual const FeatureFrame* lastFeatures() const { return nullptr; }
  /// Health. Default: always kOk (implementations without divergence detection).
  [[nodiscard]] virtual EstimatorStatus status() const {
    EstimatorStatus s;
    s.health = EstimatorHealth::kOk;
    return s;
  }
};

}  // namespace aerobat::estimation
