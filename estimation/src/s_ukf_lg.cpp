#include "aerobat/estimation/s_ukf_lg.hpp"

#include <algorithm>
#include <utility>

#include "aerobat/estimation/state_helper.hpp"

namespace aerobat::estimation {
namespace {
const EstimatorOptions& validated(const EstimatorOptions& o) {
  o.validate();
  return o;
}
}  // namespace

SUkfLg::SUkfLg(const EstimatorOptions& options)
    : options_(validated(options)),
      propagator_(options.imu),
      updater_(options.updater, options.window + 1),
      front_end_(options.front_end) {}

template <typename Fn>
void SUkfLg::forEachStep(core::TimeNs t_from, core::TimeNs t_to, Fn&& fn) const {
  if (imu_.empty()) return;
  core::TimeNs t = t_from;
  while (t < t_to) {
    const auto it = std::upper_bound(imu_.begin(), imu_.end(), t,
                                     [](core::TimeNs v, const ImuMeasurement& m) { return v < m.t_ns; });
    if (it == imu_.end()) {  // past the newest sample: hold it
      const ImuMeasurement& last = imu_.back();
      const double dt = imu_.size() >= 2 ? core::nsToSeconds(last.t_ns - imu_[imu_.size() - 2].t_ns)
                                         : core::nsToSeconds(t_to - t);
      fn(ImuMeasurement{t, last.gyro_B, last.accel_B}, ImuMeasurement{t_to, last.gyro_B, last.accel_B}, dt);
      return;
    }
    const core::TimeNs t_next = std::min(it->t_ns, t_to);
    if (it == imu_.begin()) {  // before the oldest sample (just after reset): hold it
      fn(ImuMeasurement{t, it->gyro_B, it->accel_B}, ImuMeasurement{t_next, it->gyro_B, it->accel_B},
         core::nsToSeconds(t_next - t));
    } else {
      const ImuMeasurement& a = *(it - 1);
      fn(interpolate(a, *it, t), interpolate(a, *it, t_next), core::nsToSeconds(it->t_ns - a.t_ns));
    }
    t = t_next;
  }
}

void SUkfLg::reset(const NavState& initial) {
  const Eigen::Vector3d sigmas(options_.initial_attitude_sigma, options_.initial_velocity_sigma,
                               options_.initial_position_sigma);
  filter_ = StateHelper::initialState(initial, sigmas, options_.imu.gyro_bias_sigma, options_.imu.accel_bias_sigma);
  imu_.clear();
  pending_.clear();
  features_.clear();
  front_end_.reset();
  out_ = filter_.imu;
  out_P_ = filter_.P.topLeftCorner<err::kImuDim, err::kImuDim>();
  out_gyro_ = initial.omega_B;
  last_good_ = toNav(out_, out_P_, out_gyro_);
  stats_ = SUkfLgStats{};
  frames_seen_ = 0;
  status_.health = EstimatorHealth::kOk;
  status_.reason = DivergenceReason::kNone;
  status_.t_diverged_ns = 0;
}

void SUkfLg::addImu(const core::ImuSample& sample) {
  if (status_.health != EstimatorHealth::kOk) return;
  const core::TimeNs t = sample.header.t_sample_ns;
  const core::TimeNs t_last = imu_.empty() ? filter_.imu.t_ns : imu_.back().t_ns;
  if (t <= t_last && !(imu_.empty() && t == filter_.imu.t_ns)) {
    ++stats_.imu_out_of_order;
    return;
  }
  ++stats_.imu_samples;
  const ImuMeasurement m{t, sample.gyro_B, sample.accel_B};
  // Output path: one step, exactly the one the filter will take later.
  const ImuMeasurement prev = imu_.empty() ? ImuMeasurement{out_.t_ns, m.gyro_B, m.accel_B} : imu_.back();
  imu_.push_back(m);
  if (t > out_.t_ns) {
    propagator_.propagate(out_, out_P_, interpolate(prev, m, out_.t_ns), m, core::nsToSeconds(t - prev.t_ns));
  }
  out_gyro_ = m.gyro_B;
  const DivergenceReason r = StateHelper::checkImu(out_, out_P_, options_.divergence_position_sigma_m);
  if (r != DivergenceReason::kNone) {
    declareDiverged(r, t);
    return;
  }
  last_good_ = toNav(out_, out_P_, out_gyro_);
  processPending();
  if (status_.health != EstimatorHealth::kOk) return;
  followImuWithLag();
  trimBuffer();
}

void SUkfLg::addFrame(const core::StereoFrame& frame) {
  if (status_.health != EstimatorHealth::kOk) return;
  last_features_ = front_end_.process(frame);
  have_last_ = true;
  enqueue(last_features_);
}

void SUkfLg::addLandmarks(const FeatureFrame& frame) {
  if (status_.health != EstimatorHealth::kOk) return;
  last_features_ = frame;
  have_last_ = true;
  enqueue(frame);
}

void SUkfLg::enqueue(FeatureFrame frame) {
  ++stats_.frames;
  const core::TimeNs t = frame.header.t_sample_ns;
  if (t < filter_.imu.t_ns || (!pending_.empty() && t <= pending_.back().header.t_sample_ns)) {
    ++stats_.frames_late;  // older than the filter or out of order
    return;
  }
  if (pending_.size() >= kMaxPendingFrames) {  // the IMU stopped: keep the newest frames
    pending_.pop_front();
    ++stats_.frames_late;
  }
  pending_.push_back(std::move(frame));
  processPending();
  if (status_.health == EstimatorHealth::kOk) trimBuffer();
}

void SUkfLg::processPending() {
  bool updated = false;
  while (!pending_.empty() && status_.health == EstimatorHealth::kOk) {
    const core::TimeNs t_newest = imu_.empty() ? filter_.imu.t_ns : imu_.back().t_ns;
    if (pending_.front().header.t_sample_ns > t_newest) break;  // wait for the IMU
    const FeatureFrame frame = std::move(pending_.front());
    pending_.pop_front();
    processFrame(frame);
    updated = true;
  }
  if (updated && status_.health == EstimatorHealth::kOk) refreshOutput();
}

void SUkfLg::processFrame(const FeatureFrame& frame) {
  const core::TimeNs t = frame.header.t_sample_ns;
  if (t < filter_.imu.t_ns) {
    ++stats_.frames_late;
    return;
  }
  if (!frame.intrinsics.valid()) {
    ++stats_.frames_invalid;
    return;
  }
  // frame_stride: the filter does not use the frames between strides (no clone, no update);
  // the front end tracked their features, so the tracks go on into the next clone.
  if (frames_seen_++ % static_cast<std::uint64_t>(options_.frame_stride) != 0) {
    ++stats_.frames_skipped;
    return;
  }
  propagateFilterTo(t);
  camera_ = StereoCameraModel(frame.intrinsics);

  const std::uint64_t clone_id = next_clone_id_++;
  StateHelper::augmentClone(filter_, clone_id);  // eq. 5.11
  features_.add(frame, clone_id);
  const bool window_full = static_cast<int>(filter_.clones.size()) > options_.window;
  const std::uint64_t oldest = filter_.clones.front().id;
  const std::vector<FeatureTrack> tracks =
      features_.select(clone_id, window_full ? &oldest : nullptr, options_.updater.min_track_length,
                       options_.updater.max_update_features);
  std::vector<std::int64_t> used;
  const UpdateStats u = updater_.update(filter_, tracks, camera_, used);  // eq. 5.12-5.15
  features_.consume(clone_id, used);
  if (window_full) {
    StateHelper::removeClone(filter_, 0);
    features_.removeClone(oldest);
  }

  ++stats_.frames_processed;
  stats_.last_update = u;
  if (u.used > 0) ++stats_.updates;
  stats_.features_used += static_cast<std::uint64_t>(u.used);
  stats_.features_gated += static_cast<std::uint64_t>(u.gated);
  stats_.features_failed += static_cast<std::uint64_t>(u.too_short + u.triangulation_failed + u.projection_failed);
  stats_.nis_sum += u.nis_sum;
  stats_.nis_dof += static_cast<std::uint64_t>(u.nis_dof);

  const DivergenceReason r = StateHelper::check(filter_, options_.divergence_position_sigma_m);
  if (r != DivergenceReason::kNone) declareDiverged(r, t);
}

void SUkfLg::propagateFilterTo(core::TimeNs t_ns) {
  forEachStep(filter_.imu.t_ns, t_ns, [&](const ImuMeasurement& m0, const ImuMeasurement& m1, double dt) {
    propagator_.propagate(filter_, m0, m1, dt);
  });
  filter_.imu.t_ns = std::max(filter_.imu.t_ns, t_ns);
}

void SUkfLg::followImuWithLag() {
  if (imu_.empty()) return;
  core::TimeNs target = imu_.back().t_ns - core::secondsToNs(options_.max_frame_delay_s);
  if (!pending_.empty()) target = std::min(target, pending_.front().header.t_sample_ns);
  // Whole sample intervals only, so the filter takes the same steps as the output path.
  const auto it = std::upper_bound(imu_.begin(), imu_.end(), target,
                                   [](core::TimeNs v, const ImuMeasurement& m) { return v < m.t_ns; });
  if (it == imu_.begin()) return;
  const core::TimeNs t_step = (it - 1)->t_ns;
  if (t_step > filter_.imu.t_ns) propagateFilterTo(t_step);
}

void SUkfLg::refreshOutput() {
  out_ = filter_.imu;
  out_P_ = filter_.P.topLeftCorner<err::kImuDim, err::kImuDim>();
  const core::TimeNs t_newest = imu_.empty() ? out_.t_ns : imu_.back().t_ns;
  forEachStep(out_.t_ns, t_newest, [&](const ImuMeasurement& m0, const ImuMeasurement& m1, double dt) {
    propagator_.propagate(out_, out_P_, m0, m1, dt);
  });
  if (!imu_.empty()) out_gyro_ = imu_.back().gyro_B;
  const DivergenceReason r = StateHelper::checkImu(out_, out_P_, options_.divergence_position_sigma_m);
  if (r != DivergenceReason::kNone) {
    declareDiverged(r, t_newest);
    return;
  }
  last_good_ = toNav(out_, out_P_, out_gyro_);
}

void SUkfLg::trimBuffer() {
  while (imu_.size() >= 2 && imu_[1].t_ns <= filter_.imu.t_ns) imu_.pop_front();
}

void SUkfLg::declareDiverged(DivergenceReason reason, core::TimeNs t_ns) {
  status_.health = EstimatorHealth::kDiverged;
  status_.reason = reason;
  status_.t_diverged_ns = t_ns;
  ++status_.divergences;
  pending_.clear();
}

NavState SUkfLg::toNav(const ImuState& imu, const Matrix15d& P, const Eigen::Vector3d& gyro_B) const {
  NavState n;
  n.t_ns = imu.t_ns;
  n.R_BtoW = imu.R_BtoW;
  n.v_W = imu.v_W;
  n.p_W = imu.p_W;
  n.omega_B = gyro_B - imu.bg_B;
  const Matrix9d C = StateHelper::navCovariance(imu, P);
  n.cov_diag = C.diagonal();
  n.cov_attitude = C.block<3, 3>(0, 0);
  n.cov_position = C.block<3, 3>(6, 6);
  return n;
}

NavState SUkfLg::current() const {
  if (status_.health != EstimatorHealth::kOk) return last_good_;
  return toNav(out_, out_P_, out_gyro_);
}

NavState SUkfLg::stateAt(core::TimeNs t_ns) const {
  if (status_.health != EstimatorHealth::kOk) return last_good_;
  if (t_ns == out_.t_ns) return current();
  ImuState s = filter_.imu;
  Matrix15d P = filter_.P.topLeftCorner<err::kImuDim, err::kImuDim>();
  forEachStep(s.t_ns, t_ns, [&](const ImuMeasurement& m0, const ImuMeasurement& m1, double dt) {
    propagator_.propagate(s, P, m0, m1, dt);
  });
  Eigen::Vector3d gyro = out_gyro_;
  if (!imu_.empty()) {
    const auto it = std::upper_bound(imu_.begin(), imu_.end(), t_ns,
                                     [](core::TimeNs v, const ImuMeasurement& m) { return v < m.t_ns; });
    if (it == imu_.end()) {
      gyro = imu_.back().gyro_B;
    } else if (it == imu_.begin()) {
      gyro = it->gyro_B;
    } else {
      gyro = interpolate(*(it - 1), *it, t_ns).gyro_B;
    }
  }
  return toNav(s, P, gyro);
}

Matrix9d SUkfLg::currentNavCovariance() const { return StateHelper::navCovariance(out_, out_P_); }

}  // namespace aerobat::estimation
