#include "aerobat/apps/mcap_sink.hpp"

#include <limits>
#include <stdexcept>

#include "aerobat/apps/append_file.hpp"

namespace aerobat::apps {

namespace fg = foxglove;
using fg::Channel;

McapSink::McapSink(const std::filesystem::path& path, McapSinkOptions options)
    : path_(path),
      o_(std::move(options)),
      next_flush_(std::chrono::steady_clock::now() + o_.flush_period),
      map_period_ns_(core::periodFromRateHz(o_.map_hz)) {
  mcap::McapWriterOptions w;
  w.compression = o_.compression;
  const int fd = createOutputFile(path);  // never through a planted link
  try {
    writer_ = std::make_unique<mcap::McapWriter>(fd, true, w);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  for (const fg::ChannelInfo& c : fg::channels()) {
    const std::uint16_t schema = writer_->addSchema(c.schema_name, fg::kSchemaEncoding, fg::schemaText(c.channel));
    channel_ids_[static_cast<std::size_t>(c.channel)] = writer_->addChannel(c.topic, fg::kMessageEncoding, schema);
  }
  if (!o_.run_metadata.empty() && writer_->addMetadata("run", o_.run_metadata) != mcap::WriteStatus::kOk) {
    error_ = path_.string() + ": " + writer_->error();
  }
}

McapSink::~McapSink() = default;

void McapSink::put(Channel c, core::TimeNs t_ns, const std::string& message) {
  const auto i = static_cast<std::size_t>(c);
  const auto t = static_cast<std::uint64_t>(std::max<core::TimeNs>(t_ns, 0));
  const mcap::WriteStatus s = writer_->write(channel_ids_[i], ++sequence_[i], t, t, message);
  if (s != mcap::WriteStatus::kOk && error_.empty()) {
    error_ = path_.string() + ": " + (writer_->error().empty() ? "write failed" : writer_->error());
  }
}

void McapSink::writeMap(const mapping::MapSnapshot& map) {
  const auto& g = map.grid();
  static_assert(sizeof(mapping::CellState) == 1);
  const auto cells = g.cells();
  fg::GridView view;
  view.width = g.width();
  view.height = g.height();
  view.resolution = g.resolution();
  view.origin_x = g.origin().x();
  view.origin_y = g.origin().y();
  view.z = o_.map_z_m;
  view.cells = {reinterpret_cast<const std::uint8_t*>(cells.data()), cells.size()};
  const core::TimeNs t = map.tSampleNs();
  put(Channel::kMap, t, fg::grid(t, view));

  frontier_search_.find(g, vehicle_xy_, frontier_set_);
  std::vector<fg::FrontierView> groups(frontier_set_.groups.size());
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto& src = frontier_set_.groups[k];
    groups[k].mean_W = src.mean_W;
    groups[k].cells_W.reserve(src.cells.size());
    for (const auto& c : src.cells) groups[k].cells_W.push_back(g.cellCenter(c));
  }
  put(Channel::kFrontiers, t, fg::frontiers(t, groups, g.resolution(), o_.map_z_m));
}

void McapSink::writeBatch(const RecordBatch& batch) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const TruthSample& s : batch.truth) {
    const core::TimeNs t = s.header.t_sample_ns;
    const double goal_m = (s.x.segment<3>(core::sx::kPos) - o_.goal_W).norm();
    put(Channel::kTruthState, t, fg::vehicleState(t, s.x, s.x.allFinite(), s.clearance_m, goal_m));
    put(Channel::kTruthPose, t, fg::poseInFrame(t, s.x));
    if (batch.estimates.empty()) vehicle_xy_ = s.x.segment<2>(core::sx::kPos);
  }
  for (const EstimateMsg& e : batch.estimates) {
    const core::TimeNs t = e.header.t_sample_ns;
    const double goal_m = (e.x.segment<3>(core::sx::kPos) - o_.goal_W).norm();
    put(Channel::kEstimateState, t, fg::vehicleState(t, e.x, e.valid, kNaN, goal_m));
    put(Channel::kEstimatePose, t, fg::poseInFrame(t, e.x));
    put(Channel::kCovariance, t, fg::covariance(t, e.cov_diag));
    put(Channel::kTf, t,
        fg::frameTransform(t, fg::kWorldFrame, fg::kBodyFrame, e.x.segment<3>(core::sx::kPos), fg::attitude(e.x)));
    put(Channel::kTf, t, fg::gimbalCameraTransform(t, e.x));  // as the live view sends it
    vehicle_xy_ = e.x.segment<2>(core::sx::kPos);
  }
  std::vector<Eigen::Vector3d> points;
  for (const PlanPtr& p : batch.plans) {
    if (!p) continue;
    const core::TimeNs t = p->header.t_sample_ns;
    points.clear();
    for (const auto& x : p->trajectory.x) points.push_back(x.segment<3>(core::sx::kPos));
    put(Channel::kTrajectory, t, fg::lineStrip(t, "trajectory", points, fg::kPlanColor, 0.05));
    put(Channel::kSmoothedPath, t, fg::lineStrip(t, "smoothed_path", p->smoothed_path, fg::kSmoothedPathColor, 0.03));
  }
  for (const core::Event& e : batch.events) put(Channel::kEvents, e.t_ns, fg::log(fg::eventView(e)));
  for (const MapPtr& m : batch.maps) {
    if (!m || m->tSampleNs() < next_map_ns_) continue;
    writeMap(*m);
    next_map_ns_ = m->tSampleNs() + map_period_ns_;
  }
  std::vector<fg::TaskStatView> views;
  for (const TaskStatsRecord& r : batch.task_stats) {
    views.clear();
    for (const auto& s : r.tasks) {
      views.push_back({s.name, s.rate_hz, s.deadline_ms, s.cycles, s.deadline_misses, s.overruns, s.exec_p50_us,
                       s.exec_p99_us, s.exec_max_us, s.jitter_p99_us});
    }
    put(Channel::kTaskStats, r.t_run_ns, fg::taskStats(r.t_run_ns, views));
  }
  for (const FramePtr& f : batch.frames) {
    if (!f) continue;
    const auto& img = f->left;
    const auto jpeg = fg::encodeJpeg(img.width, img.height, static_cast<int>(img.stride()), img.pixels);
    if (!jpeg.empty()) put(Channel::kCameraLeft, f->header.t_sample_ns, fg::compressedImage(f->header.t_sample_ns, jpeg));
  }
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_flush_) {
    if (writer_->flushChunk() != mcap::WriteStatus::kOk && error_.empty()) {
      error_ = path_.string() + ": " + writer_->error();
    }
    next_flush_ = now + o_.flush_period;
  }
}

void McapSink::write(const RecordBatch& batch) noexcept {
  if (!error_.empty()) return;
  try {
    writeBatch(batch);
  } catch (const std::exception& e) {
    error_ = path_.string() + ": " + e.what();
  }
}

void McapSink::finish() {
  if (writer_->close() != mcap::WriteStatus::kOk && error_.empty()) {
    error_ = path_.string() + ": " + writer_->error();
  }
  if (!error_.empty()) throw std::runtime_error(error_);
}

}  // namespace aerobat::apps
