#pragma once
/// \file channels.hpp
/// Every channel between the stack's tasks, created once by the wiring table (stack.cpp)
/// before any thread starts (DESIGN.md §4): SpscQueues for streams that must not drop
/// silently (a full queue is counted), Mailboxes for latest values. Tasks never see this
/// struct: the table hands each one the writer or reader endpoint of exactly the channels it
/// uses, and records who produces and who consumes each (wiring.hpp, `--print-wiring`).

#include <memory>

#include "aerobat/apps/messages.hpp"
#include "aerobat/apps/wiring.hpp"
#include "aerobat/control/tvlqr_policy.hpp"
#include "aerobat/core/event.hpp"
#include "aerobat/core/fault_spec.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/estimation/feature_frame.hpp"
#include "aerobat/mapping/map_snapshot.hpp"

namespace aerobat::apps {

using FramePtr = std::shared_ptr<const core::StereoFrame>;
using PolicyPtr = std::shared_ptr<const control::TvlqrPolicy>;
using MapPtr = std::shared_ptr<const mapping::MapSnapshot>;
using PlanPtr = std::shared_ptr<const PlanRecord>;
using FeatureFramePtr = std::shared_ptr<const estimation::FeatureFrame>;
using FeatureMapPtr = std::shared_ptr<const FeatureMapMsg>;

inline constexpr std::size_t kEventQueueSize = 256;
using EventChannel = QueueChannel<core::Event, kEventQueueSize>;
using EventWriter = middleware::QueueWriter<core::Event, kEventQueueSize>;
using EventReader = middleware::QueueReader<core::Event, kEventQueueSize>;

struct Channels {
  // Sensor streams and truth from the sim.
  QueueChannel<core::ImuSample, 512> imu{{"imu", "ImuSample"}};
  MailboxChannel<TruthSample> truth_to_estimation{{"truth_to_estimation", "TruthSample"}};
  QueueChannel<FramePtr, 8> frames_to_estimation{{"frames_to_estimation", "StereoFrame"}};
  QueueChannel<core::LidarScan, 64> lidar{{"lidar", "LidarScan"}};
  QueueChannel<FramePtr, 8> frames_to_mapping{{"frames_to_mapping", "StereoFrame"}};
  /// The landmark camera's observations (the visibility cost's features without S-UKF-LG).
  QueueChannel<FeatureFramePtr, 8> landmarks{{"landmarks", "FeatureFrame"}};
  // The estimate, one mailbox per reader.
  MailboxChannel<EstimateMsg> estimate_to_control{{"estimate_to_control", "EstimateMsg"}};
  MailboxChannel<EstimateMsg> estimate_to_planning{{"estimate_to_planning", "EstimateMsg"}};
  MailboxChannel<EstimateMsg> estimate_to_mapping{{"estimate_to_mapping", "EstimateMsg"}};
  // Map, plan and command.
  MailboxChannel<MapPtr> map_to_planning{{"map_to_planning", "MapSnapshot"}};
  MailboxChannel<FeatureMapPtr> features_to_planning{{"features_to_planning", "FeatureMap"}};
  MailboxChannel<PolicyPtr> policy{{"policy", "TvlqrPolicy"}};
  MailboxChannel<CommandMsg> command{{"command", "CommandMsg"}};

  // Logs and events for telemetry.
  QueueChannel<TruthSample, 4096> truth_log{{"truth_log", "TruthSample"}};
  QueueChannel<EstimateMsg, 4096> estimate_log{{"estimate_log", "EstimateMsg"}};
  QueueChannel<CommandMsg, 4096> command_log{{"command_log", "CommandMsg"}};
  QueueChannel<PlanPtr, 256> plan_log{{"plan_log", "PlanRecord"}};
  MailboxChannel<MapPtr> map_to_telemetry{{"map_to_telemetry", "MapSnapshot"}};
  /// The newest stereo frame, for aerobat/camera/left (dds.camera: true).
  MailboxChannel<FramePtr> camera_to_telemetry{{"camera_to_telemetry", "StereoFrame"}};
  EventChannel sim_events{{"sim_events", "Event"}};
  EventChannel estimation_events{{"estimation_events", "Event"}};
  EventChannel planning_events{{"planning_events", "Event"}};
  EventChannel control_events{{"control_events", "Event"}};
};

/// Push an event; a full queue is counted by the queue itself (rejectedPushes()).
inline void emitEvent(EventWriter& q, core::EventKind kind, core::TimeNs t_ns, std::string_view task,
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

/// Push the `fault` event of `fault`'s start or end (its detail: the fault as spelled, e.g.
/// camera_blackout:at=8:for=1). Not on a hot path: the text is built only when a fault changes.
inline void emitFaultEvent(EventWriter& q, const core::FaultSpec& fault, core::FaultPhase phase, core::TimeNs t_ns,
                           std::string_view task, std::uint64_t cycle) {
  core::Event e;
  e.kind = core::EventKind::kFault;
  e.t_ns = t_ns;
  e.cycle = cycle;
  e.fault = fault.kind;
  e.fault_phase = phase;
  e.value = core::nsToSeconds(fault.at_ns);
  e.setTask(task);
  e.setDetail(fault.text());
  (void)q.tryPush(e);
}

}  // namespace aerobat::apps
