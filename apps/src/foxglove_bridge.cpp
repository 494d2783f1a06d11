#include "aerobat/apps/foxglove_bridge.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

namespace aerobat::apps::foxglove {

namespace {

core::StateVector stateOf(const aerobat_msg_VehicleState& m) {
  core::StateVector x;
  for (int i = 0; i < 16; ++i) x[i] = m.x[i];
  return x;
}

/// A bounded IDL string up to its NUL (at most N bytes, should the NUL be missing).
template <std::size_t N>
std::string_view textOf(const char (&s)[N]) noexcept {
  return {s, strnlen(s, N)};
}

template <typename Seq>
bool consistent(const Seq& seq) noexcept {
  return seq._length <= seq._maximum && (seq._length == 0 || seq._buffer != nullptr);
}

}  // namespace

std::vector<FoxgloveServer::Channel> serverChannels() {
  std::vector<FoxgloveServer::Channel> out;
  for (const auto& c : channels()) {
    out.push_back({channelId(c.channel), std::string(c.topic), std::string(c.schema_name), schemaText(c.channel)});
  }
  return out;
}

FoxgloveBridge::FoxgloveBridge(Options options, Wanted wanted)
    : o_(options),
      wanted_(std::move(wanted)),
      map_period_ns_(core::periodFromRateHz(options.map_max_hz)),
      state_period_ns_(core::periodFromRateHz(options.state_max_hz)) {}

void FoxgloveBridge::emit(Channel c, core::TimeNs t_ns, std::string payload) {
  ++made_[static_cast<std::size_t>(c)];
  out_.push_back({channelId(c), static_cast<std::uint64_t>(std::max<core::TimeNs>(t_ns, 0)), std::move(payload)});
}

std::vector<FoxgloveServer::Message> FoxgloveBridge::take() {
  std::vector<FoxgloveServer::Message> out;
  out.swap(out_);
  return out;
}

void FoxgloveBridge::onSample(dds::TopicId id, const aerobat_msg_VehicleState& m, core::TimeNs) {
  const core::TimeNs t = m.header.t_sample;
  // Decimation: keep a sample at least a period (less an eighth, for the producer's grid)
  // after the last one kept; a sample from the past (a new run) restarts it.
  core::TimeNs& last = id == dds::TopicId::kTruth ? last_truth_ns_ : last_estimate_ns_;
  if (last != INT64_MIN && t >= last && t - last < state_period_ns_ - state_period_ns_ / 8) {
    ++decimated_;
    return;
  }
  last = t;
  const core::StateVector x = stateOf(m);
  if (id == dds::TopicId::kTruth) {
    if (wanted(Channel::kTruthPose)) emit(Channel::kTruthPose, t, poseInFrame(t, x));
    if (wanted(Channel::kTruthState)) {
      emit(Channel::kTruthState, t, vehicleState(t, x, m.valid, m.clearance_m, m.goal_distance_m));
    }
    return;
  }
  if (wanted(Channel::kTf)) {
    emit(Channel::kTf, t, frameTransform(t, kWorldFrame, kBodyFrame, x.segment<3>(core::sx::kPos), attitude(x)));
    emit(Channel::kTf, t, gimbalCameraTransform(t, x));
  }
  if (wanted(Channel::kEstimatePose)) emit(Channel::kEstimatePose, t, poseInFrame(t, x));
  if (wanted(Channel::kEstimateState)) {
    emit(Channel::kEstimateState, t,
         vehicleState(t, x, m.valid, std::numeric_limits<double>::quiet_NaN(), m.goal_distance_m));
  }
  if (wanted(Channel::kCovariance)) {
    Eigen::Matrix<double, 9, 1> cov;
    for (int i = 0; i < 9; ++i) cov[i] = m.cov_diag[i];
    emit(Channel::kCovariance, t, covariance(t, cov));
  }
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_ControlInput&, core::TimeNs) {
  // The input has no channel of its own (aerobat monitor shows it).
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_Trajectory& m, core::TimeNs) {
  const core::TimeNs t = m.header.t_sample;
  // An infeasible cycle carries no knots: the vehicle flies on the last plan, which stays drawn.
  if (wanted(Channel::kTrajectory) && consistent(m.knots) && m.knots._length > 0) {
    std::vector<Eigen::Vector3d> pts(m.knots._length);
    for (std::uint32_t k = 0; k < m.knots._length; ++k) {
      const double* x = m.knots._buffer[k].x;
      pts[k] = {x[0], x[1], x[2]};
    }
    emit(Channel::kTrajectory, t, lineStrip(t, "trajectory", pts, m.feasible ? kPlanColor : kInfeasiblePlanColor, 0.05));
  }
  if (wanted(Channel::kSmoothedPath) && consistent(m.smoothed_path) && m.smoothed_path._length > 0) {
    std::vector<Eigen::Vector3d> pts(m.smoothed_path._length);
    for (std::uint32_t k = 0; k < m.smoothed_path._length; ++k) {
      const auto& p = m.smoothed_path._buffer[k];
      pts[k] = {p.x, p.y, p.z};
    }
    emit(Channel::kSmoothedPath, t, lineStrip(t, "smoothed_path", pts, kSmoothedPathColor, 0.03));
  }
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_OccupancyGrid2D& m, core::TimeNs t_recv_ns) {
  const std::size_t n = static_cast<std::size_t>(std::max(m.width, 0)) * static_cast<std::size_t>(std::max(m.height, 0));
  if (!consistent(m.cells) || m.width <= 0 || m.height <= 0 || m.cells._length != n || !(m.resolution > 0.0)) {
    ++skipped_;
    return;
  }
  map_.valid = true;
  map_.t_ns = m.header.t_sample;
  map_.cells.assign(m.cells._buffer, m.cells._buffer + n);
  map_.view = {m.width, m.height, m.resolution, m.origin_x, m.origin_y, o_.map_z_m, map_.cells};
  map_pending_ = true;
  flush(t_recv_ns);
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_Frontiers& m, core::TimeNs t_recv_ns) {
  if (!consistent(m.groups)) {
    ++skipped_;
    return;
  }
  frontiers_.valid = true;
  frontiers_.t_ns = m.header.t_sample;
  frontiers_.groups.resize(m.groups._length);
  for (std::uint32_t g = 0; g < m.groups._length; ++g) {
    const auto& in = m.groups._buffer[g];
    auto& [mean, cells] = frontiers_.groups[g];
    mean = {in.mean_x, in.mean_y};
    cells.clear();
    if (!consistent(in.cells)) continue;
    for (std::uint32_t c = 0; c < in.cells._length; ++c) cells.push_back({in.cells._buffer[c].col, in.cells._buffer[c].row});
  }
  frontiers_pending_ = true;
  flush(t_recv_ns);
}

void FoxgloveBridge::flush(core::TimeNs now_ns) {
  if (!(map_pending_ || frontiers_pending_) || now_ns < next_map_ns_) return;
  bool sent = false;
  if (map_pending_ && wanted(Channel::kMap)) {
    emitMap();
    map_pending_ = false;
    sent = true;
  }
  if (frontiers_pending_ && map_.valid && wanted(Channel::kFrontiers)) {
    emitFrontiers();
    frontiers_pending_ = false;
    sent = true;
  }
  // The period starts at a send: what could not go yet (no reader, no map) goes when it can.
  if (sent) next_map_ns_ = now_ns + map_period_ns_;
}

void FoxgloveBridge::emitMap() { emit(Channel::kMap, map_.t_ns, grid(map_.t_ns, map_.view)); }

void FoxgloveBridge::emitFrontiers() {
  const GridView& g = map_.view;
  std::vector<FrontierView> views(frontiers_.groups.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& [mean, cells] = frontiers_.groups[i];
    views[i].mean_W = mean;
    views[i].cells_W.reserve(cells.size());
    for (const auto& [col, row] : cells) {
      views[i].cells_W.emplace_back(g.origin_x + (col + 0.5) * g.resolution, g.origin_y + (row + 0.5) * g.resolution);
    }
  }
  emit(Channel::kFrontiers, frontiers_.t_ns, frontiers(frontiers_.t_ns, views, g.resolution, o_.map_z_m));
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_TaskStats& m, core::TimeNs) {
  if (!wanted(Channel::kTaskStats)) return;
  if (!consistent(m.tasks)) {
    ++skipped_;
    return;
  }
  std::vector<TaskStatView> views(m.tasks._length);
  for (std::uint32_t i = 0; i < m.tasks._length; ++i) {
    const auto& s = m.tasks._buffer[i];
    views[i] = {textOf(s.name), s.rate_hz,     s.deadline_ms, s.cycles,      s.deadline_misses,
                s.overruns,     s.exec_p50_us, s.exec_p99_us, s.exec_max_us, s.jitter_p99_us};
  }
  emit(Channel::kTaskStats, m.header.t_sample, taskStats(m.header.t_sample, views));
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_Event& m, core::TimeNs) {
  if (!wanted(Channel::kEvents)) return;
  const EventView e{m.header.t_sample, textOf(m.kind), textOf(m.task), m.cycle, m.value, textOf(m.detail)};
  emit(Channel::kEvents, e.t_ns, log(e));
}

void FoxgloveBridge::onSample(dds::TopicId, const aerobat_msg_Image& m, core::TimeNs) {
  if (!wanted(Channel::kCameraLeft)) return;
  const std::size_t n = static_cast<std::size_t>(std::max(m.width, 0)) * static_cast<std::size_t>(std::max(m.height, 0));
  if (!consistent(m.data) || textOf(m.encoding) != "mono8" || n == 0 || m.data._length != n) {
    ++skipped_;
    return;
  }
  const auto jpeg = encodeJpeg(m.width, m.height, m.width, {m.data._buffer, n}, o_.jpeg_quality);
  if (jpeg.empty()) {
    ++skipped_;
    return;
  }
  emit(Channel::kCameraLeft, m.header.t_sample, compressedImage(m.header.t_sample, jpeg));
}

}  // namespace aerobat::apps::foxglove
