#pragma once
/// \file s_ukf_lg.hpp
/// S-UKF-LG: stereo MSCKF with an unscented Kalman filter on Lie groups (thesis §5.2.1;
/// Brossard, Bonnabel & Barrau 2018), behind the Estimator interface.
///
/// How the estimation task drives it (one thread, in time order):
///   reset(initial)        once, from the mission's initial state (and after a divergence);
///   addImu(sample)        per IMU sample: RK4 propagation of the output state (cheap);
///   addFrame(frame)       per stereo frame: image front end, then -- as soon as the IMU has
///                         reached the frame time -- propagation of the filter to it, clone
///                         augmentation, MSCKF update, marginalisation (see below);
///   addLandmarks(f)       instead of addFrame, for the landmark camera / external features;
///   current(), stateAt(t) the estimate; status() the health (kDiverged -> an event, then reset()).
///
/// Timing: the filter (mean + covariance with clones) lags the newest IMU sample by up to
/// max_frame_delay_s so that a frame that arrives after later IMU samples is still processed
/// at its own time. current() / stateAt(t) are the filter propagated through the buffered IMU
/// samples (IMU block of the covariance included), refreshed after every update.
///
/// Sliding window and marginalisation: one clone per frame (per frame_stride frames), at most
/// `window` clones. At each clone the features whose track ended, and -- when the window is
/// full -- those seen in the oldest clone, are used (longest first, at most
/// max_update_features), then the oldest clone is dropped (its remaining observations are
/// discarded). An observation is used once.
///
/// Camera model: the gimballed rig of stereo_camera_model.hpp (camera at the body position,
/// level, heading = yaw of R_BtoW); clones are body poses. UKF-LG parameters: sigma points per
/// clone block at +-alpha sqrt(6 + kappa) sigma (defaults alpha = 1e-3, kappa = 0).
///
/// Thread safety: not thread-safe; one instance per thread (the estimation task's).
///
/// Divergence: non-finite mean or covariance (e.g. from a NaN IMU sample), a covariance that is
/// no longer positive semi-definite, or a position sigma above divergence_position_sigma_m make
/// the status kDiverged; the filter then ignores its inputs and current() returns the last
/// healthy estimate until reset().

#include <cstdint>
#include <deque>

#include <Eigen/Core>

#include "aerobat/estimation/estimator.hpp"
#include "aerobat/estimation/estimator_options.hpp"
#include "aerobat/estimation/feature_database.hpp"
#include "aerobat/estimation/filter_state.hpp"
#include "aerobat/estimation/imu_propagator.hpp"
#include "aerobat/estimation/msckf_updater.hpp"
#include "aerobat/estimation/stereo_camera_model.hpp"
#include "aerobat/estimation/stereo_front_end.hpp"

namespace aerobat::estimation {

/// Counters since the last reset().
struct SUkfLgStats {
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_out_of_order = 0;   ///< samples not newer than the previous one: ignored
  std::uint64_t frames = 0;             ///< feature frames received (addFrame or addLandmarks)
  std::uint64_t frames_processed = 0;   ///< clones added
  std::uint64_t frames_skipped = 0;     ///< between two frame_stride frames: no clone, no update
  std::uint64_t frames_late = 0;        ///< older than the filter time, out of order, or overflow: dropped
  std::uint64_t frames_invalid = 0;     ///< without valid intrinsics: dropped
  std::uint64_t updates = 0;            ///< updates that used at least one feature
  std::uint64_t features_used = 0;
  std::uint64_t features_gated = 0;
  std::uint64_t features_failed = 0;    ///< triangulation or projection failed, or too short
  double nis_sum = 0.0;                 ///< sum of r^T S^-1 r of the used features
  std::uint64_t nis_dof = 0;            ///< ... and of their degrees of freedom
  UpdateStats last_update;
};

class SUkfLg final : public Estimator {
 public:
  /// Frames kept while waiting for the IMU (beyond that the oldest is dropped as late).
  static constexpr std::size_t kMaxPendingFrames = 8;

  /// Throws core::ConfigError when `options` are invalid.
  explicit SUkfLg(const EstimatorOptions& options = EstimatorOptions{});

  void reset(const NavState& initial) override;
  void addImu(const core::ImuSample& sample) override;
  void addFrame(const core::StereoFrame& frame) override;
  void addLandmarks(const FeatureFrame& frame) override;
  [[nodiscard]] NavState current() const override;
  /// From the filter (last update) through the buffered IMU samples to t_ns, the last sample
  /// held beyond it. A time before the filter's own returns the filter state (see its t_ns).
  [[nodiscard]] NavState stateAt(core::TimeNs t_ns) const override;
  [[nodiscard]] EstimatorStatus status() const override { return status_; }
  [[nodiscard]] const FeatureFrame* lastFeatures() const override { return have_last_ ? &last_features_ : nullptr; }

  /// Full 9x9 covariance of current()'s [attitude, velocity, position] errors (NavState convention).
  [[nodiscard]] Matrix9d currentNavCovariance() const;
  /// The filter itself (at its own, lagging, time).
  [[nodiscard]] const FilterState& filterState() const noexcept { return filter_; }
  [[nodiscard]] const SUkfLgStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const EstimatorOptions& options() const noexcept { return options_; }

 private:
  void enqueue(FeatureFrame frame);
  void processPending();
  void processFrame(const FeatureFrame& frame);
  void propagateFilterTo(core::TimeNs t_ns);
  void followImuWithLag();
  void refreshOutput();
  void trimBuffer();
  void declareDiverged(DivergenceReason reason, core::TimeNs t_ns);
  /// Call fn(m0, m1, sample_dt_s) for each propagation step from t_from to t_to over the
  /// buffered samples (linear interpolation inside, the end samples held outside).
  template <typename Fn>
  void forEachStep(core::TimeNs t_from, core::TimeNs t_to, Fn&& fn) const;
  [[nodiscard]] NavState toNav(const ImuState& imu, const Matrix15d& P, const Eigen::Vector3d& gyro_B) const;

  EstimatorOptions options_;
  ImuPropagator propagator_;
  MsckfUpdater updater_;
  StereoFrontEnd front_end_;
  FeatureDatabase features_;
  StereoCameraModel camera_;
  FilterState filter_;
  std::deque<ImuMeasurement> imu_;   ///< from the last sample at or before the filter time on
  std::deque<FeatureFrame> pending_; ///< frames waiting for the IMU to reach their time
  ImuState out_;                     ///< output state at the newest sample
  Matrix15d out_P_ = Matrix15d::Zero();
  Eigen::Vector3d out_gyro_ = Eigen::Vector3d::Zero();
  NavState last_good_;
  EstimatorStatus status_;
  SUkfLgStats stats_;
  std::uint64_t next_clone_id_ = 1;
  std::uint64_t frames_seen_ = 0;  ///< valid frames in time since reset() (frame_stride)
  FeatureFrame last_features_;  ///< the newest frame fed (lastFeatures())
  bool have_last_ = false;
};

}  // namespace aerobat::estimation
