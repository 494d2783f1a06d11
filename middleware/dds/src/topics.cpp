#include "aerobat/dds/topics.hpp"

#include <ctime>

namespace aerobat::dds {

std::string_view topicName(TopicId id) noexcept {
  switch (id) {
    case TopicId::kTruth: return "aerobat/state/truth";
    case TopicId::kEstimate: return "aerobat/state/estimate";
    case TopicId::kControl: return "aerobat/control";
    case TopicId::kTrajectory: return "aerobat/trajectory";
    case TopicId::kMap: return "aerobat/map";
    case TopicId::kFrontiers: return "aerobat/frontiers";
    case TopicId::kTaskStats: return "aerobat/task_stats";
    case TopicId::kEvents: return "aerobat/events";
    case TopicId::kCamera: return "aerobat/camera/left";
  }
  return "aerobat/unknown";
}

namespace {

bool isReliable(TopicId id) noexcept {
  return !(id == TopicId::kTruth || id == TopicId::kEstimate || id == TopicId::kControl || id == TopicId::kCamera);
}

void setCommon(const Qos& q, TopicId id, core::TimeNs deadline_ns) {
  dds_qset_reliability(q.get(), isReliable(id) ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q.get(), id == TopicId::kMap ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (deadline_ns > 0) dds_qset_deadline(q.get(), deadline_ns);
}

}  // namespace

Qos writerQos(TopicId id, core::TimeNs deadline_ns) {
  Qos q;
  setCommon(q, id, deadline_ns);
  if (id == TopicId::kEvents) {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  }
  return q;
}

Qos readerQos(TopicId id, int depth, core::TimeNs deadline_ns) {
  Qos q;
  setCommon(q, id, deadline_ns);
  if (id == TopicId::kEvents) {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  }
  return q;
}

core::TimeNs monotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<core::TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace aerobat::dds
