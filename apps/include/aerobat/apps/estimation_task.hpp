#pragma once
/// \file estimation_task.hpp
/// The `estimation` task: runs the mission's estimator on the IMU stream (and, for S-UKF-LG,
/// the stereo frames) and publishes the state estimate to control, planning and mapping.
/// `truth` passes the simulator's state through; `imu` is the dead-reckoning baseline; `ukf`
/// is S-UKF-LG (thesis §5.2.1) with the mission's `estimation:` options.
/// Actuator entries (deflections, thrust) come from servo feedback in every mode.
///
/// Each cycle feeds every IMU sample and frame that arrived, in time order (a frame after the
/// IMU sample of the same sim step), then publishes stateAt(release) with the covariance
/// diagonal. Like the thesis, the estimator starts from the mission's known initial state.
///
/// Divergence (S-UKF-LG's status() turning kDiverged): an kEstimatorReset event, then a
/// re-initialisation from the last healthy estimate -- never from the truth -- with the
/// configured initial covariance. The published estimate stays the last healthy one meanwhile.
///
/// Perception: every camera frame the estimator saw (S-UKF-LG's front-end features) or, when
/// connected, every landmark-camera frame (truth and imu estimators) counts towards the
/// perception figures of EstimateMsg. With the `features` port connected (the visibility cost)
/// those frames' features are triangulated at the estimate of their time into a FeatureWindow
/// and the window's newest are published to planning after every cycle that saw a frame.

#include <cstdint>
#include <memory>

#include "aerobat/apps/channels.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/estimation/estimator.hpp"
#include "aerobat/estimation/estimator_options.hpp"
#include "aerobat/estimation/feature_window.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

class EstimationTask final : public middleware::Task {
 public:
  struct Options {
    core::EstimatorKind estimator = core::EstimatorKind::kTruth;
    estimation::EstimatorOptions ukf;  ///< used by kUkf
    double theta_max_rad = 0.75;       ///< θ_max of the perception figures' σ (planner.visibility)
    double feature_window_s = 0.2;     ///< features published: those of the last window_s
    int max_features = 64;             ///< ... at most this many, newest first
  };
  struct Ports {
    middleware::MailboxReader<TruthSample> truth;  ///< initial state, servo feedback, pass-through
    middleware::QueueReader<core::ImuSample, 512> imu;
    middleware::QueueReader<FramePtr, 8> frames;  ///< connected for S-UKF-LG
    middleware::QueueReader<FeatureFramePtr, 8> landmarks;  ///< the landmark camera (no S-UKF-LG)
    middleware::MailboxWriter<FeatureMapPtr> features;      ///< to planning: the visibility cost's features
    middleware::MailboxWriter<EstimateMsg> to_control, to_planning, to_mapping;
    middleware::QueueWriter<EstimateMsg, 4096> log;
    EventWriter events;
  };
  EstimationTask(const middleware::TaskConfig& config, const Options& options, Ports ports);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;

  /// Divergences detected (and filter re-initialisations done). After run() only.
  [[nodiscard]] std::uint64_t divergences() const noexcept { return divergences_; }

 private:
  /// Feed the queued IMU samples and frames in time order.
  void feedSensors(core::TimeNs t_release_ns);
  /// kDiverged -> event and reset from the last healthy estimate.
  void handleDivergence(core::TimeNs t_release_ns);
  /// Count a frame's perception figures; add its features to the window (features port) as
  /// seen from the estimate `at_frame`.
  void onFrame(const estimation::FeatureFrame& frame, const estimation::NavState& at_frame);
  /// The landmark camera's queued frames (estimators without a front end), seen from `truth`
  /// (the pass-through) or, when null, from the estimate at each frame's time.
  void feedLandmarks(const estimation::NavState* truth);

  Ports ports_;
  std::unique_ptr<estimation::Estimator> estimator_;  ///< null for truth
  bool initialised_ = false;
  EstimateMsg pending_;
  bool have_pending_ = false;
  std::uint64_t seq_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t divergences_ = 0;
  Options o_;
  estimation::FeatureWindow window_;
  bool new_features_ = false;
  std::shared_ptr<FeatureMapMsg> pending_features_;
  // Perception figures (EstimateMsg).
  int features_tracked_ = 0;
  double visibility_ = 0.0;
  std::uint64_t frames_ = 0;
  double visibility_sum_ = 0.0;
  double features_sum_ = 0.0;
};

}  // namespace aerobat::apps
