#pragma once
/// \file channels.hpp
/// Every channel between the stack's tasks, created once by the run command before any thread
/// starts (DESIGN.md §4): SpscQueues for streams that must not drop silently (a full queue is
/// counted), Mailboxes for latest values. Each channel has exactly one producer task and one
/// consumer task, named next to it.

#include <memory>

#include "aerobat/apps/messages.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/event.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/middleware/mailbox.hpp"
#include "aerobat/middleware/spsc_queue.hpp"

namespace aerobat::apps {

using EventQueue = middleware::SpscQueue<core::Event, 256>;
using FramePtr = std::shared_ptr<const core::StereoFrame>;
using PolicyPtr = std::shared_ptr<const control::TvlqrPolicy>;
using MapPtr = std::shared_ptr<const mapping::MapSnapshot>;
using PlanPtr = std::shared_ptr<const PlanRecord>;

struct Channels {
  // sim -> estimation
  middleware::SpscQueue<core::ImuSample, 512> imu;
  middleware::Mailbox<TruthSample> truth_to_estimation;  ///< truth pass-through, servo feedback
  middleware::SpscQueue<FramePtr, 8> frames_to_estimation;
  // sim -> mapping
  middleware::SpscQueue<core::LidarScan, 64> lidar;
  middleware::SpscQueue<FramePtr, 8> frames_to_mapping;
  // estimation -> control, planning, mapping
  middleware::Mailbox<EstimateMsg> estimate_to_control;
  middleware::Mailbox<EstimateMsg> estimate_to_planning;
  middleware::Mailbox<EstimateMsg> estimate_to_mapping;
  // mapping -> planning
  middleware::Mailbox<MapPtr> map_to_planning;
  // planning -> control
  middleware::Mailbox<PolicyPtr> policy;
  // control -> sim
  middleware::Mailbox<CommandMsg> command;

  // Logs to telemetry (one producer each, consumer: telemetry).
  middleware::SpscQueue<TruthSample, 4096> truth_log;        ///< sim
  middleware::SpscQueue<EstimateMsg, 4096> estimate_log;     ///< estimation
  middleware::SpscQueue<CommandMsg, 4096> command_log;       ///< control
  middleware::SpscQueue<PlanPtr, 256> plan_log;              ///< planning
  middleware::Mailbox<MapPtr> map_to_telemetry;              ///< mapping
  EventQueue sim_events, estimation_events, mapping_events, planning_events, control_events;
};

/// Push an event; a full queue is counted by the queue itself (rejectedPushes()).
inline void emitEvent(EventQueue& q, core::EventKind kind, core::TimeNs t_ns, std::string_view task,
                      std::string_view detail, double value = 0.0, std::uint64_t cycle = 0) noexcept {
  core::Event e;
  e.kind = kind;
  e.t_ns = t_ns;
  e.cycle = cycle;
  e.value = value;
  e.setTask(task);
  e.setDetail(detail);
  (void)q.tryPush(e);
}

}  // namespace aerobat::apps
