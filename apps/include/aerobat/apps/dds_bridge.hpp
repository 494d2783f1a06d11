#pragma once
/// \file dds_bridge.hpp
/// Publishes what the telemetry task drains onto the DDS topics of DESIGN.md §6
/// (aerobat::dds; topic names and QoS in aerobat/dds/topics.hpp).
///
/// On the wire every t_sample/t_publish is CLOCK_MONOTONIC ns: t_sample = the executor's
/// epoch + the message's run-time stamp (virtual time in lockstep, where the epoch is 0),
/// t_publish = just before dds_write; seq counts the writes per topic from 1.
///
/// Deadline QoS of the state topics = 2 periods of the rate samples reach the wire: the
/// telemetry task forwards the 100 Hz state in bursts once per telemetry period, so the
/// period is max(producer period, telemetry period) (100 ms with the default 20 Hz telemetry).
///
/// Threads: construct and destroy on the main thread before/after the run; every publish*()
/// from the telemetry task only (its step() and finish()).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aerobat/apps/messages.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/core/event.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/topics.hpp"
#include "aerobat/dds/writer.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/middleware/task_stats.hpp"

namespace aerobat::apps {

class DdsBridge {
 public:
  /// Creates the participant (domain and interface from mission.dds) and one writer per
  /// topic. Throws dds::DdsError (or std::invalid_argument) when DDS cannot start.
  explicit DdsBridge(const Mission& mission);

  /// Deadline QoS of a state topic produced at `producer_hz` and forwarded at `telemetry_hz`.
  [[nodiscard]] static core::TimeNs stateDeadlineNs(double producer_hz, double telemetry_hz) noexcept;

  /// Telemetry thread. CLOCK_MONOTONIC of run time 0 (Executor::epochNs()).
  void setEpochNs(core::TimeNs epoch_ns) noexcept { epoch_ns_ = epoch_ns; }

  void publishTruth(const TruthSample& t);
  void publishEstimate(const EstimateMsg& e);
  void publishCommand(const CommandMsg& c);
  void publishPlan(const PlanRecord& p);
  void publishMap(const mapping::MapSnapshot& map);
  /// The frontiers of `map` reachable from p_vehicle_W.
  void publishFrontiers(const mapping::MapSnapshot& map, const Eigen::Vector2d& p_vehicle_W);
  void publishTaskStats(const std::vector<middleware::TaskStatsSnapshot>& tasks, core::TimeNs t_run_ns);
  void publishEvent(const core::Event& e);
  /// The frame's left image on aerobat/camera/left (mono8).
  void publishImage(const core::StereoFrame& frame);

  /// Writes done / refused so far, over all topics.
  [[nodiscard]] std::uint64_t writes() const noexcept { return writes_; }
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }
  /// One line for the run's start: domain, interface, state deadline.
  [[nodiscard]] std::string describe() const;

 private:
  aerobat_msg_Header header(dds::TopicId id, core::TimeNs t_sample_run_ns);
  template <typename W, typename T>
  void put(W& w, const T& sample) {
    ++writes_;
    if (!w.write(sample)) ++failures_;
  }

  const Mission& mission_;
  dds::Participant participant_;
  core::TimeNs state_deadline_ns_;
  dds::Writer<aerobat_msg_VehicleState> truth_, estimate_;
  dds::Writer<aerobat_msg_ControlInput> control_;
  dds::Writer<aerobat_msg_Trajectory> trajectory_;
  dds::Writer<aerobat_msg_OccupancyGrid2D> map_;
  dds::Writer<aerobat_msg_Frontiers> frontiers_;
  dds::Writer<aerobat_msg_TaskStats> task_stats_;
  dds::Writer<aerobat_msg_Event> events_;
  dds::Writer<aerobat_msg_Image> camera_;
  core::TimeNs epoch_ns_ = 0;
  std::array<std::uint64_t, dds::kAllTopics.size()> seq_{};
  std::uint64_t writes_ = 0;
  std::uint64_t failures_ = 0;
  // Scratch reused between writes (the sequences point into them).
  std::vector<aerobat_msg_Knot> knots_;
  std::vector<aerobat_msg_Point3> smoothed_;
  std::vector<aerobat_msg_TaskStat> stats_;
  std::vector<aerobat_msg_Frontier> groups_;
  std::vector<std::vector<aerobat_msg_GridCell>> group_cells_;
  mapping::FrontierSearch frontier_search_;
  mapping::FrontierSet frontier_set_;
};

}  // namespace aerobat::apps
