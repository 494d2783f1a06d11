#include "aerobat/apps/estimation_task.hpp"

#include <string>

#include "aerobat/estimation/imu_dead_reckoning.hpp"
#include "aerobat/estimation/s_ukf_lg.hpp"
#include "aerobat/estimation/stereo_camera_model.hpp"

namespace aerobat::apps {

EstimationTask::EstimationTask(const middleware::TaskConfig& config, const Options& options, Ports ports)
    : middleware::Task(config), ports_(std::move(ports)), o_(options), window_(options.feature_window_s) {
  if (options.estimator == core::EstimatorKind::kImu) estimator_ = std::make_unique<estimation::ImuDeadReckoning>();
  if (options.estimator == core::EstimatorKind::kUkf) estimator_ = std::make_unique<estimation::SUkfLg>(options.ukf);
}

void EstimationTask::feedSensors(core::TimeNs t_release_ns) {
  // Time order; at equal times the IMU sample first (the filter waits for it anyway).
  while (true) {
    core::ImuSample* s = ports_.imu.front();
    FramePtr* f = ports_.frames.front();
    if (!s && !f) return;
    const bool imu_first = s && (!f || !*f || s->header.t_sample_ns <= (*f)->header.t_sample_ns);
    if (imu_first) {
      estimator_->addImu(*s);
      ports_.imu.pop();
    } else {
      if (*f) {
        estimator_->addFrame(**f);
        if (const estimation::FeatureFrame* ff = estimator_->lastFeatures()) {
          onFrame(*ff, estimator_->stateAt(ff->header.t_sample_ns));
        }
      }
      ports_.frames.pop();
    }
    if (estimator_->status().health == estimation::EstimatorHealth::kDiverged) {
      handleDivergence(t_release_ns);
    }
  }
}

void EstimationTask::onFrame(const estimation::FeatureFrame& frame, const estimation::NavState& at_frame) {
  features_tracked_ = static_cast<int>(frame.features.size());
  visibility_ = estimation::frameVisibility(frame, o_.theta_max_rad);
  ++frames_;
  visibility_sum_ += visibility_;
  features_sum_ += features_tracked_;
  if (!ports_.features.connected()) return;
  window_.add(frame, estimation::StereoCameraModel::leftCamera(at_frame.R_BtoW, at_frame.p_W));
  new_features_ = true;
}

void EstimationTask::feedLandmarks(const estimation::NavState* truth) {
  for (FeatureFramePtr* f = ports_.landmarks.front(); f != nullptr; f = ports_.landmarks.front()) {
    if (*f) onFrame(**f, truth != nullptr ? *truth : estimator_->stateAt((*f)->header.t_sample_ns));
    ports_.landmarks.pop();
  }
}

void EstimationTask::handleDivergence(core::TimeNs t_release_ns) {
  const estimation::EstimatorStatus st = estimator_->status();
  ++divergences_;
  // The last healthy estimate (current() while diverged), not the truth; zero variances make
  // reset() take the configured initial covariance (estimation.initial_*_sigma).
  estimation::NavState restart = estimator_->current();
  restart.cov_diag.setZero();
  estimator_->reset(restart);
  // Fits core::Event's 95 characters with the longest reason.
  const std::string detail =
      std::string("diverged (") + estimation::reasonName(st.reason) + "); restarted from last healthy estimate";
  emitEvent(ports_.events, core::EventKind::kEstimatorReset,
            st.t_diverged_ns != 0 ? st.t_diverged_ns : t_release_ns, "estimation", detail,
            static_cast<double>(divergences_), cycle_);
}

void EstimationTask::step(core::TimeNs t_release_ns) {
  ++cycle_;
  const auto truth = ports_.truth.read();
  if (truth.generation == 0) return;  // the sim has not produced anything yet
  const TruthSample& t = truth.value;
  if (!estimator_) {
    pending_.x = t.x;
    pending_.header.t_sample_ns = t.header.t_sample_ns;
    ports_.imu.drain();  // the pass-through uses no sensor
    ports_.frames.drain();
    const estimation::NavState truth_nav = estimation::navStateFrom(t.x, t.header.t_sample_ns);
    feedLandmarks(&truth_nav);
  } else {
    if (!initialised_) {
      // Like the thesis, the filter starts from the known initial state.
      estimator_->reset(estimation::navStateFrom(t.x, t.header.t_sample_ns));
      initialised_ = true;
    }
    feedSensors(t_release_ns);
    feedLandmarks(nullptr);
    // Propagated to the release (held past the newest sample if the sim's is not in yet).
    const estimation::NavState nav = estimator_->stateAt(t_release_ns);
    pending_.x = t.x;  // actuator entries: servo feedback
    estimation::writeNavState(nav, pending_.x);
    pending_.cov_diag = nav.cov_diag;
    pending_.cov_attitude = nav.cov_attitude;
    pending_.cov_position = nav.cov_position;
    pending_.header.t_sample_ns = nav.t_ns;
  }
  pending_.features_tracked = features_tracked_;
  pending_.visibility = visibility_;
  pending_.frames = frames_;
  pending_.visibility_sum = visibility_sum_;
  pending_.features_sum = features_sum_;
  if (new_features_) {
    auto msg = std::make_shared<FeatureMapMsg>();
    msg->header = {t_release_ns, 0, frames_};
    msg->p_W = window_.recent(t_release_ns, static_cast<std::size_t>(o_.max_features));
    pending_features_ = std::move(msg);
    new_features_ = false;
  }
  pending_.valid = pending_.x.allFinite();
  pending_.header.seq = ++seq_;
  have_pending_ = true;
}

void EstimationTask::commit(core::TimeNs t_visible_ns) {
  if (!have_pending_) return;
  pending_.header.t_publish_ns = t_visible_ns;
  ports_.to_control.write(pending_);
  ports_.to_planning.write(pending_);
  ports_.to_mapping.write(pending_);
  (void)ports_.log.tryPush(pending_);
  have_pending_ = false;
  if (pending_features_) {
    pending_features_->header.t_publish_ns = t_visible_ns;
    ports_.features.write(FeatureMapPtr(std::move(pending_features_)));
    pending_features_.reset();
  }
}

}  // namespace aerobat::apps
