#include "aerobat/apps/monitor_view.hpp"

#include <cmath>
#include <utility>

#include "aerobat/apps/json_text.hpp"

namespace aerobat::apps {

using dds::TopicId;

namespace {
double speedOf(const aerobat_msg_VehicleState& s) { return std::sqrt(s.x[10] * s.x[10] + s.x[11] * s.x[11] + s.x[12] * s.x[12]); }
}  // namespace

MonitorView::MonitorView(core::TimeNs t_join_ns) : meters_(dds::kAllTopics.size(), TopicMeter(t_join_ns)) {}

void MonitorView::count(TopicId id, const aerobat_msg_Header& h, core::TimeNs t_recv_ns) {
  meters_.at(index(id)).onSample(h.seq, h.t_publish, t_recv_ns);
}

void MonitorView::onSample(TopicId id, const aerobat_msg_VehicleState& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  (id == TopicId::kTruth ? last_truth_ : last_estimate_) = m;
}

void MonitorView::onSample(TopicId id, const aerobat_msg_ControlInput& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  last_control_ = m;
}

void MonitorView::onSample(TopicId id, const aerobat_msg_Trajectory& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  last_plan_seq_ = m.plan_seq;
  last_plan_feasible_ = m.feasible;
  last_plan_knots_ = m.knots._length;
  last_plan_smoothed_ = m.smoothed_path._length;
  if (!m.feasible) ++infeasible_plans_;
}

void MonitorView::onSample(TopicId id, const aerobat_msg_OccupancyGrid2D& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  map_w_ = m.width;
  map_h_ = m.height;
  map_res_ = m.resolution;
}

void MonitorView::onSample(TopicId id, const aerobat_msg_Frontiers& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  frontier_groups_ = m.groups._length;
}

void MonitorView::onSample(TopicId id, const aerobat_msg_TaskStats& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  tasks_.assign(m.tasks._buffer, m.tasks._buffer + m.tasks._length);
}

void MonitorView::onSample(TopicId id, const aerobat_msg_Event& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  EventLine e{core::nsToSeconds(m.t_run), m.kind, m.task, m.detail, m.cycle, m.value};
  ++event_counts_[e.kind];
  ++event_counts_[e.kind + ":" + e.task];
  latest_events_.push_back(std::move(e));
  if (latest_events_.size() > kLatestEvents) latest_events_.pop_front();
}

void MonitorView::onSample(TopicId id, const aerobat_msg_Image& m, core::TimeNs t_recv_ns) {
  count(id, m.header, t_recv_ns);
  image_w_ = m.width;
  image_h_ = m.height;
}

void MonitorView::setDeadlineWatch(TopicId id, core::TimeNs deadline_ns, std::uint32_t missed) noexcept {
  Watch& w = watches_[index(id)];
  w.known = true;
  w.deadline_ns = deadline_ns;
  w.missed = missed;
}

bool MonitorView::anyReceived() const noexcept {
  for (const auto& m : meters_) {
    if (m.received() > 0) return true;
  }
  return false;
}

void MonitorView::resetWindows() noexcept {
  for (auto& m : meters_) m.resetWindow();
}

void MonitorView::printTable(std::FILE* out, int domain, const std::string& interface_name, double elapsed_s,
                             double window_s, bool whole_run) const {
  std::fprintf(out, "aerobat monitor: domain %d on %s, %.1f s%s\n", domain, interface_name.c_str(), elapsed_s,
               whole_run ? " (whole run)" : "");
  std::fprintf(out, "%-24s %8s %9s %11s %11s %8s %9s\n", "topic", "received", "rate Hz", "lat p50 us", "lat p99 us",
               "dropped", "deadline");
  for (const TopicId id : dds::kAllTopics) {
    const TopicMeter& m = meter(id);
    std::fprintf(out, "%-24s %8llu %9.1f %11.1f %11.1f %8llu ", std::string(dds::topicName(id)).c_str(),
                 static_cast<unsigned long long>(m.received()), whole_run ? m.meanRateHz() : m.windowRateHz(window_s),
                 m.latencyUs(0.5, whole_run), m.latencyUs(0.99, whole_run), static_cast<unsigned long long>(m.dropped()));
    const Watch& w = watches_[index(id)];
    if (w.known) {
      std::fprintf(out, "%3u missed (%.0f ms)\n", w.missed, core::nsToSeconds(w.deadline_ns) * 1e3);
    } else {
      std::fprintf(out, "%9s\n", "-");
    }
  }
  if (!tasks_.empty()) {
    std::fprintf(out, "\n%-11s %7s %8s %7s %8s %10s %10s %10s %11s\n", "task", "rate Hz", "cycles", "misses", "overruns",
                 "exec p50us", "exec p99us", "exec maxus", "jitter p99us");
    for (const auto& t : tasks_) {
      std::fprintf(out, "%-11s %7.1f %8llu %7llu %8llu %10.1f %10.1f %10.1f %11.1f\n", t.name, t.rate_hz,
                   static_cast<unsigned long long>(t.cycles), static_cast<unsigned long long>(t.deadline_misses),
                   static_cast<unsigned long long>(t.overruns), t.exec_p50_us, t.exec_p99_us, t.exec_max_us,
                   t.jitter_p99_us);
    }
  }
  if (!latest_events_.empty()) {
    std::fprintf(out, "\nlatest events:\n");
    for (const auto& e : latest_events_) {
      std::fprintf(out, "  t=%7.2f s  %-16s %-10s cycle %-6llu value %-9.3g %s\n", e.t_s, e.kind.c_str(), e.task.c_str(),
                   static_cast<unsigned long long>(e.cycle), e.value, e.detail.c_str());
    }
  }
  if (meter(TopicId::kTruth).received() > 0) {
    const auto& s = last_truth_;
    std::fprintf(out, "\nvehicle (truth): pos [%6.2f %6.2f %5.2f] m  speed %5.2f m/s  clearance %5.2f m  goal %6.2f m\n",
                 s.x[0], s.x[1], s.x[2], speedOf(s), s.clearance_m, s.goal_distance_m);
  }
  if (meter(TopicId::kEstimate).received() > 0) {
    const auto& s = last_estimate_;
    std::fprintf(out, "vehicle (estimate): pos [%6.2f %6.2f %5.2f] m  speed %5.2f m/s  goal %6.2f m\n", s.x[0], s.x[1],
                 s.x[2], speedOf(s), s.goal_distance_m);
  }
  if (meter(TopicId::kTrajectory).received() > 0) {
    std::fprintf(out, "plan %llu: %s, %u knots, %u smoothed-path points; %llu infeasible so far\n",
                 static_cast<unsigned long long>(last_plan_seq_), last_plan_feasible_ ? "feasible" : "infeasible",
                 last_plan_knots_, last_plan_smoothed_, static_cast<unsigned long long>(infeasible_plans_));
  }
  if (meter(TopicId::kMap).received() > 0) {
    std::fprintf(out, "map %dx%d cells at %.2f m; %u frontiers\n", map_w_, map_h_, map_res_, frontier_groups_);
  }
  if (meter(TopicId::kCamera).received() > 0) std::fprintf(out, "camera %dx%d mono8\n", image_w_, image_h_);
  std::fflush(out);
}

std::string MonitorView::json(const char* type, double elapsed_s, double window_s, bool whole_run) const {
  Json j;
  j["type"] = type;
  j["elapsed_s"] = elapsed_s;
  j["topics"] = Json::object();
  for (const TopicId id : dds::kAllTopics) {
    const TopicMeter& m = meter(id);
    Json& t = j["topics"][std::string(dds::topicName(id))];
    t["received"] = static_cast<unsigned long long>(m.received());
    t["rate_hz"] = whole_run ? m.meanRateHz() : m.windowRateHz(window_s);
    t["latency_p50_us"] = m.latencyUs(0.5, whole_run);
    t["latency_p99_us"] = m.latencyUs(0.99, whole_run);
    t["latency_max_us"] = m.latencyUs(1.0, whole_run);
    t["dropped"] = static_cast<unsigned long long>(m.dropped());
    t["out_of_order"] = static_cast<unsigned long long>(m.outOfOrder());
    const Watch& wt = watches_[index(id)];
    if (wt.known) {
      t["deadline_ms"] = core::nsToSeconds(wt.deadline_ns) * 1e3;
      t["deadline_missed"] = static_cast<unsigned long long>(wt.missed);
    }
  }
  j["tasks"] = Json::object();
  for (const auto& t : tasks_) {
    j["tasks"][t.name] = Json{{"rate_hz", t.rate_hz},
                              {"deadline_ms", t.deadline_ms},
                              {"cycles", static_cast<unsigned long long>(t.cycles)},
                              {"deadline_misses", static_cast<unsigned long long>(t.deadline_misses)},
                              {"overruns", static_cast<unsigned long long>(t.overruns)},
                              {"exec_p50_us", t.exec_p50_us},
                              {"exec_p99_us", t.exec_p99_us},
                              {"exec_max_us", t.exec_max_us},
                              {"jitter_p99_us", t.jitter_p99_us}};
  }
  j["event_counts"] = Json::object();
  for (const auto& [k, n] : event_counts_) j["event_counts"][k] = static_cast<unsigned long long>(n);
  j["latest_events"] = Json::array();
  for (const auto& e : latest_events_) {
    j["latest_events"].push_back(Json{{"t_s", e.t_s},
                                      {"kind", e.kind},
                                      {"task", e.task},
                                      {"cycle", static_cast<unsigned long long>(e.cycle)},
                                      {"value", e.value},
                                      {"detail", e.detail}});
  }
  if (meter(TopicId::kTruth).received() > 0) {
    const auto& s = last_truth_;
    j["vehicle"] = Json{{"position", Json::array({s.x[0], s.x[1], s.x[2]})},
                        {"speed_mps", speedOf(s)},
                        {"clearance_m", s.clearance_m},
                        {"goal_distance_m", s.goal_distance_m}};
  }
  return jsonText(j);
}

}  // namespace aerobat::apps
