#include "aerobat/apps/estimation_task.hpp"

#include "aerobat/estimation/imu_dead_reckoning.hpp"

namespace aerobat::apps {

EstimationTask::EstimationTask(const Mission& mission, Channels& channels)
    : middleware::Task(mission.task("estimation")), mission_(mission), ch_(channels) {
  if (mission.estimator == "imu") estimator_ = std::make_unique<estimation::ImuDeadReckoning>();
}

void EstimationTask::step(core::TimeNs t_release_ns) {
  (void)t_release_ns;
  const auto truth = ch_.truth_to_estimation.read();
  if (truth.generation == 0) return;  // the sim has not produced anything yet
  const TruthSample& t = truth.value;
  if (!estimator_) {
    pending_.x = t.x;
    pending_.header.t_sample_ns = t.header.t_sample_ns;
    while (ch_.imu.tryPop()) {
    }  // the pass-through does not use the IMU
  } else {
    if (!initialised_) {
      // Like the thesis, the filter starts from the known initial state.
      estimator_->reset(estimation::navStateFrom(t.x, t.header.t_sample_ns));
      initialised_ = true;
    }
    while (auto* s = ch_.imu.front()) {
      estimator_->addImu(*s);
      ch_.imu.pop();
    }
    const estimation::NavState nav = estimator_->current();
    pending_.x = t.x;  // actuator entries: servo feedback
    estimation::writeNavState(nav, pending_.x);
    pending_.cov_diag = nav.cov_diag;
    pending_.header.t_sample_ns = nav.t_ns;
  }
  pending_.valid = pending_.x.allFinite();
  pending_.header.seq = ++seq_;
  have_pending_ = true;
}

void EstimationTask::commit(core::TimeNs t_visible_ns) {
  if (!have_pending_) return;
  pending_.header.t_publish_ns = t_visible_ns;
  ch_.estimate_to_control.write(pending_);
  ch_.estimate_to_planning.write(pending_);
  ch_.estimate_to_mapping.write(pending_);
  (void)ch_.estimate_log.tryPush(pending_);
  have_pending_ = false;
}

}  // namespace aerobat::apps
