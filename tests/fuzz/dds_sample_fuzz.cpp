// Fuzz target: a DDS sample as `aerobat monitor` receives it. The input's first byte picks the
// topic (its value modulo 9, in dds::kAllTopics order: truth, estimate, control, trajectory,
// map, frontiers, task_stats, events, camera); the rest is the serialized payload a writer would send
// (CDR with its 4-byte encapsulation header). The payload is decoded by Cyclone DDS's own
// deserializer for the topic's type, as a reader does (SampleCodec), and the sample goes to
// the monitor's MonitorView, which then renders its table and JSON. Refused bytes are fine (a
// reader drops them); a crash, a sanitizer report, or a decoded sample the monitor cannot
// trust — a bounded string without its terminating NUL, a sequence longer than its buffer —
// is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "aerobat/apps/monitor_view.hpp"
#include "dds_sample_codec.hpp"
#include "fuzz_support.hpp"

namespace {

using aerobat::dds::TopicId;

template <std::size_t N>
void requireTerminated(const char (&s)[N]) {
  if (strnlen(s, N) >= N) __builtin_trap();
}

template <typename Seq>
void requireConsistent(const Seq& seq) {
  if (seq._length > seq._maximum || (seq._length > 0 && seq._buffer == nullptr)) __builtin_trap();
}

void check(const aerobat_msg_VehicleState&) {}
void check(const aerobat_msg_ControlInput&) {}
void check(const aerobat_msg_Trajectory& m) {
  requireConsistent(m.knots);
  requireConsistent(m.smoothed_path);
}
void check(const aerobat_msg_OccupancyGrid2D& m) { requireConsistent(m.cells); }
void check(const aerobat_msg_Frontiers& m) {
  requireConsistent(m.groups);
  for (std::uint32_t i = 0; i < m.groups._length; ++i) requireConsistent(m.groups._buffer[i].cells);
}
void check(const aerobat_msg_TaskStats& m) {
  requireConsistent(m.tasks);
  for (std::uint32_t i = 0; i < m.tasks._length; ++i) requireTerminated(m.tasks._buffer[i].name);
}
void check(const aerobat_msg_Event& m) {
  requireTerminated(m.kind);
  requireTerminated(m.task);
  requireTerminated(m.detail);
}
void check(const aerobat_msg_Image& m) {
  requireTerminated(m.encoding);
  requireConsistent(m.data);
}

const aerobat::fuzz::SampleCodec& codec() {
  static const aerobat::fuzz::SampleCodec c;
  return c;
}

/// Where the monitor's table goes.
std::FILE* nullOut() {
  static std::FILE* const f = std::fopen("/dev/null", "w");
  return f;
}

/// Decode `payload` as topic `id`'s type T and show it as the monitor would.
template <typename T>
void receive(TopicId id, std::string_view payload) {
  (void)codec().decode<T>(id, payload, [&](const T& m) {
    check(m);
    aerobat::apps::MonitorView view(/*t_join_ns=*/0);
    view.onSample(id, m, /*t_recv_ns=*/1'000'000'000);
    view.onSample(id, m, /*t_recv_ns=*/1'100'000'000);  // a duplicate: out of order
    view.printTable(nullOut(), aerobat::fuzz::kFuzzDomain, "lo", 1.0, 1.0, false);
    (void)view.json("summary", 1.0, 1.0, true);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view payload = aerobat::fuzz::asText(data + 1, size - 1);
  switch (aerobat::dds::kAllTopics[data[0] % aerobat::dds::kAllTopics.size()]) {
    case TopicId::kTruth: receive<aerobat_msg_VehicleState>(TopicId::kTruth, payload); break;
    case TopicId::kEstimate: receive<aerobat_msg_VehicleState>(TopicId::kEstimate, payload); break;
    case TopicId::kControl: receive<aerobat_msg_ControlInput>(TopicId::kControl, payload); break;
    case TopicId::kTrajectory: receive<aerobat_msg_Trajectory>(TopicId::kTrajectory, payload); break;
    case TopicId::kMap: receive<aerobat_msg_OccupancyGrid2D>(TopicId::kMap, payload); break;
    case TopicId::kFrontiers: receive<aerobat_msg_Frontiers>(TopicId::kFrontiers, payload); break;
    case TopicId::kTaskStats: receive<aerobat_msg_TaskStats>(TopicId::kTaskStats, payload); break;
    case TopicId::kEvents: receive<aerobat_msg_Event>(TopicId::kEvents, payload); break;
    case TopicId::kCamera: receive<aerobat_msg_Image>(TopicId::kCamera, payload); break;
  }
  return 0;
}
