#pragma once
/// \file topics.hpp
/// The topics of DESIGN.md §6 — name, IDL type and QoS — in one place, so the publisher
/// (telemetry) and every subscriber (`aerobat monitor`, tests) agree by construction.
///
/// | topic                  | type            | writer QoS                                        |
/// |------------------------|-----------------|---------------------------------------------------|
/// | aerobat/state/truth    | VehicleState    | best effort, keep last 1, deadline (see below)    |
/// | aerobat/state/estimate | VehicleState    | best effort, keep last 1, deadline                |
/// | aerobat/control        | ControlInput    | best effort, keep last 1                          |
/// | aerobat/trajectory     | Trajectory      | reliable, keep last 1                             |
/// | aerobat/map            | OccupancyGrid2D | reliable, transient local, keep last 1            |
/// | aerobat/frontiers      | Frontiers       | reliable, keep last 1                             |
/// | aerobat/task_stats     | TaskStats       | reliable, keep last 1 (published at 2 Hz)         |
/// | aerobat/events         | Event           | reliable, keep all                                |
/// | aerobat/camera/left    | Image           | best effort, keep last 1 (dds.camera: true)       |
///
/// Deadline on the state topics = 2 periods of the rate the samples reach the wire (the
/// caller computes it; see DdsBridge). Readers made by readerQos() are compatible with these
/// writers and keep a deeper history, so a reader that takes once per wake-up still sees
/// every sample of a burst.

#include <array>
#include <cstdint>
#include <string_view>

#include <dds/dds.h>

#include "aerobat/core/time.hpp"
#include "aerobat_msg.h"

namespace aerobat::dds {

/// New topics are appended (the fuzz corpus picks a topic by its index in kAllTopics).
enum class TopicId : std::uint8_t {
  kTruth, kEstimate, kControl, kTrajectory, kMap, kFrontiers, kTaskStats, kEvents, kCamera
};

inline constexpr std::array<TopicId, 9> kAllTopics = {
    TopicId::kTruth,     TopicId::kEstimate,  TopicId::kControl, TopicId::kTrajectory, TopicId::kMap,
    TopicId::kFrontiers, TopicId::kTaskStats, TopicId::kEvents,  TopicId::kCamera};

/// The DDS topic name, e.g. "aerobat/state/truth".
[[nodiscard]] std::string_view topicName(TopicId id) noexcept;
/// True for the topics with a deadline QoS (the two state topics).
[[nodiscard]] constexpr bool hasDeadline(TopicId id) noexcept {
  return id == TopicId::kTruth || id == TopicId::kEstimate;
}

/// Owning dds_qos_t.
class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& o) noexcept : q_(o.q_) { o.q_ = nullptr; }
  Qos& operator=(Qos&&) = delete;
  [[nodiscard]] dds_qos_t* get() const noexcept { return q_; }

 private:
  dds_qos_t* q_;
};

/// Writer QoS of `id` per the table above. `deadline_ns` > 0 sets the deadline (state topics).
[[nodiscard]] Qos writerQos(TopicId id, core::TimeNs deadline_ns = 0);
/// Reader QoS matching writerQos(id): same reliability and durability, history keep last
/// `depth` (keep all for events), deadline `deadline_ns` when > 0 (must be >= the writer's).
[[nodiscard]] Qos readerQos(TopicId id, int depth = 256, core::TimeNs deadline_ns = 0);

/// IDL type of each topic.
template <TopicId Id> struct TopicType;
template <> struct TopicType<TopicId::kTruth> { using type = aerobat_msg_VehicleState; };
template <> struct TopicType<TopicId::kEstimate> { using type = aerobat_msg_VehicleState; };
template <> struct TopicType<TopicId::kControl> { using type = aerobat_msg_ControlInput; };
template <> struct TopicType<TopicId::kTrajectory> { using type = aerobat_msg_Trajectory; };
template <> struct TopicType<TopicId::kMap> { using type = aerobat_msg_OccupancyGrid2D; };
template <> struct TopicType<TopicId::kFrontiers> { using type = aerobat_msg_Frontiers; };
template <> struct TopicType<TopicId::kTaskStats> { using type = aerobat_msg_TaskStats; };
template <> struct TopicType<TopicId::kEvents> { using type = aerobat_msg_Event; };
template <> struct TopicType<TopicId::kCamera> { using type = aerobat_msg_Image; };
template <TopicId Id> using TopicType_t = typename TopicType<Id>::type;

/// The idlc descriptor of each IDL type.
template <typename T> const dds_topic_descriptor_t& descriptorOf();
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_VehicleState>() { return aerobat_msg_VehicleState_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_ControlInput>() { return aerobat_msg_ControlInput_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_Trajectory>() { return aerobat_msg_Trajectory_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_OccupancyGrid2D>() { return aerobat_msg_OccupancyGrid2D_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_Frontiers>() { return aerobat_msg_Frontiers_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_TaskStats>() { return aerobat_msg_TaskStats_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_Event>() { return aerobat_msg_Event_desc; }
template <> inline const dds_topic_descriptor_t& descriptorOf<aerobat_msg_Image>() { return aerobat_msg_Image_desc; }

/// CLOCK_MONOTONIC now, ns: the clock of every t_sample/t_publish on the wire.
[[nodiscard]] core::TimeNs monotonicNowNs() noexcept;

}  // namespace aerobat::dds
