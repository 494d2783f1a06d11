#include "aerobat/apps/dds_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace aerobat::apps {

using dds::TopicId;

namespace {

template <std::size_t N>
void copyText(char (&dst)[N], std::string_view src) noexcept {
  const std::size_t n = std::min(N - 1, src.size());
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

template <typename Seq, typename V>
void pointAt(Seq& seq, V& storage) noexcept {
  seq._buffer = storage.data();
  seq._length = static_cast<std::uint32_t>(storage.size());
  seq._maximum = seq._length;
  seq._release = false;
}

core::TimeNs deadlineFor(const Mission& m, const char* producer) {
  return DdsBridge::stateDeadlineNs(m.task(producer).rateHz(), m.task("telemetry").rateHz());
}

}  // namespace

core::TimeNs DdsBridge::stateDeadlineNs(double producer_hz, double telemetry_hz) noexcept {
  const double period_s = std::max(1.0 / producer_hz, 1.0 / telemetry_hz);
  return core::secondsToNs(2.0 * period_s);
}

DdsBridge::DdsBridge(const Mission& mission)
    : mission_(mission),
      participant_(mission.dds.domain, mission.dds.interface),
      state_deadline_ns_(std::max(deadlineFor(mission, "sim"), deadlineFor(mission, "estimation"))),
      truth_(participant_, TopicId::kTruth, dds::writerQos(TopicId::kTruth, deadlineFor(mission, "sim"))),
      estimate_(participant_, TopicId::kEstimate, dds::writerQos(TopicId::kEstimate, deadlineFor(mission, "estimation"))),
      control_(participant_, TopicId::kControl, dds::writerQos(TopicId::kControl)),
      trajectory_(participant_, TopicId::kTrajectory, dds::writerQos(TopicId::kTrajectory)),
      map_(participant_, TopicId::kMap, dds::writerQos(TopicId::kMap)),
      frontiers_(participant_, TopicId::kFrontiers, dds::writerQos(TopicId::kFrontiers)),
      task_stats_(participant_, TopicId::kTaskStats, dds::writerQos(TopicId::kTaskStats)),
      events_(participant_, TopicId::kEvents, dds::writerQos(TopicId::kEvents)),
      camera_(participant_, TopicId::kCamera, dds::writerQos(TopicId::kCamera)) {}

std::string DdsBridge::describe() const {
  std::ostringstream os;
  os << "domain " << participant_.domain() << " on interface " << participant_.interfaceName() << ", "
     << dds::kAllTopics.size() << " topics, state deadline " << core::nsToSeconds(state_deadline_ns_) * 1e3 << " ms";
  return os.str();
}

aerobat_msg_Header DdsBridge::header(TopicId id, core::TimeNs t_sample_run_ns) {
  aerobat_msg_Header h{};
  h.t_sample = epoch_ns_ + t_sample_run_ns;
  h.t_publish = dds::monotonicNowNs();
  h.seq = ++seq_[static_cast<std::size_t>(id)];
  return h;
}

void DdsBridge::publishTruth(const TruthSample& t) {
  aerobat_msg_VehicleState m{};
  m.header = header(TopicId::kTruth, t.header.t_sample_ns);
  std::copy(t.x.data(), t.x.data() + 16, m.x);
  m.valid = t.x.allFinite();
  m.clearance_m = t.clearance_m;
  m.goal_distance_m = (t.x.segment<3>(core::sx::kPos) - mission_.goal.position_W).norm();
  put(truth_, m);
}

void DdsBridge::publishEstimate(const EstimateMsg& e) {
  aerobat_msg_VehicleState m{};
  m.header = header(TopicId::kEstimate, e.header.t_sample_ns);
  std::copy(e.x.data(), e.x.data() + 16, m.x);
  std::copy(e.cov_diag.data(), e.cov_diag.data() + 9, m.cov_diag);
  m.valid = e.valid;
  m.clearance_m = std::numeric_limits<double>::quiet_NaN();
  m.goal_distance_m = (e.x.segment<3>(core::sx::kPos) - mission_.goal.position_W).norm();
  put(estimate_, m);
}

void DdsBridge::publishCommand(const CommandMsg& c) {
  aerobat_msg_ControlInput m{};
  m.header = header(TopicId::kControl, c.header.t_sample_ns);
  std::copy(c.u.data(), c.u.data() + 4, m.u);
  m.policy_seq = c.policy_seq;
  m.holding = c.holding;
  put(control_, m);
}

void DdsBridge::publishPlan(const PlanRecord& p) {
  aerobat_msg_Trajectory m{};
  m.header = header(TopicId::kTrajectory, p.header.t_sample_ns);
  m.plan_seq = p.header.seq;
  m.t_start = p.trajectory.empty() ? 0 : epoch_ns_ + p.trajectory.t_start_ns;
  m.h = p.trajectory.h_s;
  m.feasible = p.feasible;
  m.solve_ms = p.solve_ms;
  m.cycle_ms = p.cycle_ms;
  knots_.resize(p.trajectory.x.size());
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    std::copy(p.trajectory.x[k].data(), p.trajectory.x[k].data() + 16, knots_[k].x);
    std::copy(p.trajectory.u[k].data(), p.trajectory.u[k].data() + 4, knots_[k].u);
  }
  pointAt(m.knots, knots_);
  smoothed_.resize(p.smoothed_path.size());
  for (std::size_t i = 0; i < smoothed_.size(); ++i) {
    smoothed_[i] = {p.smoothed_path[i].x(), p.smoothed_path[i].y(), p.smoothed_path[i].z()};
  }
  pointAt(m.smoothed_path, smoothed_);
  put(trajectory_, m);
}

void DdsBridge::publishMap(const mapping::MapSnapshot& map) {
  const auto& g = map.grid();
  aerobat_msg_OccupancyGrid2D m{};
  m.header = header(TopicId::kMap, map.tSampleNs());
  m.map_seq = map.seq();
  m.width = g.width();
  m.height = g.height();
  m.resolution = g.resolution();
  m.origin_x = g.origin().x();
  m.origin_y = g.origin().y();
  static_assert(sizeof(mapping::CellState) == 1);
  const auto cells = g.cells();
  // The writer only reads the buffer; CellState's values are the wire's octets.
  m.cells._buffer = const_cast<std::uint8_t*>(reinterpret_cast<const std::uint8_t*>(cells.data()));
  m.cells._length = m.cells._maximum = static_cast<std::uint32_t>(cells.size());
  m.cells._release = false;
  put(map_, m);
}

void DdsBridge::publishFrontiers(const mapping::MapSnapshot& map, const Eigen::Vector2d& p_vehicle_W) {
  frontier_search_.find(map.grid(), p_vehicle_W, frontier_set_);
  const auto& groups = frontier_set_.groups;
  groups_.resize(groups.size());
  group_cells_.resize(groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) {
    auto& out = groups_[i];
    out.mean_x = groups[i].mean_W.x();
    out.mean_y = groups[i].mean_W.y();
    out.nearest_to_mean = {groups[i].nearest_to_mean.col, groups[i].nearest_to_mean.row};
    group_cells_[i].resize(groups[i].cells.size());
    for (std::size_t c = 0; c < groups[i].cells.size(); ++c) {
      group_cells_[i][c] = {groups[i].cells[c].col, groups[i].cells[c].row};
    }
    pointAt(out.cells, group_cells_[i]);
  }
  aerobat_msg_Frontiers m{};
  m.header = header(TopicId::kFrontiers, map.tSampleNs());
  m.map_seq = map.seq();
  pointAt(m.groups, groups_);
  put(frontiers_, m);
}

void DdsBridge::publishTaskStats(const std::vector<middleware::TaskStatsSnapshot>& tasks, core::TimeNs t_run_ns) {
  stats_.resize(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto& s = tasks[i];
    auto& o = stats_[i];
    copyText(o.name, s.name);
    o.rate_hz = s.rate_hz;
    o.deadline_ms = s.deadline_ms;
    o.cycles = s.cycles;
    o.deadline_misses = s.deadline_misses;
    o.overruns = s.overruns;
    o.exec_p50_us = s.exec_p50_us;
    o.exec_p99_us = s.exec_p99_us;
    o.exec_max_us = s.exec_max_us;
    o.jitter_p99_us = s.jitter_p99_us;
  }
  aerobat_msg_TaskStats m{};
  m.header = header(TopicId::kTaskStats, t_run_ns);
  pointAt(m.tasks, stats_);
  put(task_stats_, m);
}

void DdsBridge::publishEvent(const core::Event& e) {
  aerobat_msg_Event m{};
  m.header = header(TopicId::kEvents, e.t_ns);
  m.t_run = e.t_ns;
  copyText(m.kind, core::eventKindName(e.kind));
  copyText(m.task, e.taskName());
  m.cycle = e.cycle;
  m.exec_ns = e.exec_ns;
  m.deadline_ns = e.deadline_ns;
  m.value = e.value;
  copyText(m.detail, e.detailText());
  put(events_, m);
}

void DdsBridge::publishImage(const core::StereoFrame& frame) {
  const core::ImageU8& img = frame.left;
  aerobat_msg_Image m{};
  m.header = header(TopicId::kCamera, frame.header.t_sample_ns);
  m.width = img.width;
  m.height = img.height;
  copyText(m.encoding, "mono8");
  m.fx = frame.fx;
  m.fy = frame.fy;
  m.cx = frame.cx;
  m.cy = frame.cy;
  // The writer only reads the buffer.
  m.data._buffer = const_cast<std::uint8_t*>(img.data());
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(img.pixels.size());
  m.data._release = false;
  put(camera_, m);
}

}  // namespace aerobat::apps
