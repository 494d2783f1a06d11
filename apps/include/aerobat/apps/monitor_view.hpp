#pragma once
/// \file monitor_view.hpp
/// What `aerobat monitor` keeps from the samples it takes — a TopicMeter per topic, the latest
/// vehicle states, plan, map size, task statistics and events — and how it shows them (the
/// table, the JSON lines). A plain class fed with decoded samples and no DDS entity, so tests
/// and the DDS sample fuzz target (tests/fuzz/dds_sample_fuzz.cpp) drive it directly; the
/// monitor (monitor_command.cpp) owns the readers and hands every sample it takes to it.
///
/// Threads: one thread (the monitor's).

#include <array>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "aerobat/apps/topic_meter.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::apps {

class MonitorView {
 public:
  /// How many events the table and the JSON show.
  static constexpr std::size_t kLatestEvents = 8;

  /// `t_join_ns`: when the monitor's readers were created (CLOCK_MONOTONIC; see TopicMeter).
  explicit MonitorView(core::TimeNs t_join_ns);

  /// One sample of topic `id`, taken at `t_recv_ns` (CLOCK_MONOTONIC). `id` must be a topic
  /// of the sample's type (dds::TopicType).
  void onSample(dds::TopicId id, const aerobat_msg_VehicleState& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_ControlInput& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Trajectory& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_OccupancyGrid2D& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Frontiers& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_TaskStats& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Event& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Image& m, core::TimeNs t_recv_ns);

  /// A state topic's deadline watcher: the deadline its writer offers and the
  /// requested-deadline misses so far (shown from the first call on).
  void setDeadlineWatch(dds::TopicId id, core::TimeNs deadline_ns, std::uint32_t missed) noexcept;

  [[nodiscard]] const TopicMeter& meter(dds::TopicId id) const { return meters_.at(index(id)); }
  [[nodiscard]] bool anyReceived() const noexcept;
  /// Start a new window (rate, latency) on every topic.
  void resetWindows() noexcept;

  /// The table to `out`: rates, latencies, drops and deadlines per topic, task statistics,
  /// latest events, vehicle, plan and map. Window figures, or whole-run ones.
  void printTable(std::FILE* out, int domain, const std::string& interface_name, double elapsed_s, double window_s,
                  bool whole_run) const;
  /// The same as one JSON object, `{"type": type, ...}` (`monitor --json`).
  [[nodiscard]] std::string json(const char* type, double elapsed_s, double window_s, bool whole_run) const;

 private:
  struct Watch {
    bool known = false;
    core::TimeNs deadline_ns = 0;
    std::uint32_t missed = 0;
  };
  struct EventLine {
    double t_s = 0.0;
    std::string kind, task, detail;
    std::uint64_t cycle = 0;
    double value = 0.0;
  };
  static std::size_t index(dds::TopicId id) noexcept { return static_cast<std::size_t>(id); }
  void count(dds::TopicId id, const aerobat_msg_Header& h, core::TimeNs t_recv_ns);

  std::vector<TopicMeter> meters_;  ///< by TopicId
  std::array<Watch, dds::kAllTopics.size()> watches_{};

  aerobat_msg_VehicleState last_truth_{}, last_estimate_{};
  aerobat_msg_ControlInput last_control_{};
  std::uint64_t last_plan_seq_ = 0, infeasible_plans_ = 0;
  bool last_plan_feasible_ = false;
  std::uint32_t last_plan_knots_ = 0, last_plan_smoothed_ = 0, frontier_groups_ = 0;
  int image_w_ = 0, image_h_ = 0;
  int map_w_ = 0, map_h_ = 0;
  double map_res_ = 0.0;
  std::vector<aerobat_msg_TaskStat> tasks_;
  std::map<std::string, std::uint64_t> event_counts_;  // "kind" and "kind:task"
  std::deque<EventLine> latest_events_;
};

}  // namespace aerobat::apps
