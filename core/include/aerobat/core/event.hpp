#pragma once
/// \file event.hpp
/// Run-time events (deadline miss, infeasible plan, collision, goal, ...). Trivially copyable
/// with fixed-size text so they travel through SpscQueue without allocating; the telemetry
/// task writes them to events.jsonl and the `aerobat/events` DDS topic.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>

#include "aerobat/core/fault_kind.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::core {

enum class EventKind : std::uint8_t {
  kDeadlineMiss,     ///< a task's step ended after release + deadline
  kOverrun,          ///< a task's release was skipped (previous step ran past it)
  kInfeasiblePlan,   ///< the planner rejected its solution; control keeps the previous one
  kNoPolicy,         ///< control has no valid policy and holds level flight
  kCollision,        ///< the vehicle touched a wall, the floor or the ceiling
  kGoalReached,      ///< within the goal tolerance
  kTimeout,          ///< the mission time limit passed
  kEstimatorReset,   ///< divergence detected; the filter was re-initialised
  kDdsUnavailable,   ///< DDS failed to start; the flight goes on without it
  kQueueFull,        ///< a stream queue rejected items
  kInfo,             ///< anything else worth a line
  kAborted,          ///< a signal stopped the run (value: the signal number)
  kFault,            ///< an injected fault started or ended (Event::fault, Event::fault_phase)
};

/// Stable lower-case name for files and topics.
constexpr std::string_view eventKindName(EventKind k) noexcept {
  switch (k) {
    case EventKind::kDeadlineMiss: return "deadline_miss";
    case EventKind::kOverrun: return "overrun";
    case EventKind::kInfeasiblePlan: return "infeasible_plan";
    case EventKind::kNoPolicy: return "no_policy";
    case EventKind::kCollision: return "collision";
    case EventKind::kGoalReached: return "goal_reached";
    case EventKind::kTimeout: return "timeout";
    case EventKind::kEstimatorReset: return "estimator_reset";
    case EventKind::kDdsUnavailable: return "dds_unavailable";
    case EventKind::kQueueFull: return "queue_full";
    case EventKind::kInfo: return "info";
    case EventKind::kAborted: return "aborted";
    case EventKind::kFault: return "fault";
  }
  return "unknown";
}

struct Event {
  static constexpr std::size_t kNameLen = 16;
  static constexpr std::size_t kDetailLen = 96;

  TimeNs t_ns = 0;                 ///< run time the event refers to (release time for misses)
  EventKind kind = EventKind::kInfo;
  std::array<char, kNameLen> task{};    ///< producing task, NUL-terminated
  std::uint64_t cycle = 0;              ///< task cycle index, where it applies
  TimeNs exec_ns = 0;                   ///< execution time (misses)
  TimeNs deadline_ns = 0;               ///< relative deadline (misses)
  double value = 0.0;                   ///< kind-specific figure (e.g. defect, distance)
  std::array<char, kDetailLen> detail{};  ///< short free text, NUL-terminated
  FaultKind fault = FaultKind::kNone;     ///< kFault: which fault
  FaultPhase fault_phase = FaultPhase::kStart;  ///< kFault: its start or its end

  void setTask(std::string_view name) noexcept { copyText(task.data(), kNameLen, name); }
  void setDetail(std::string_view text) noexcept { copyText(detail.data(), kDetailLen, text); }
  [[nodiscard]] std::string_view taskName() const noexcept { return {task.data()}; }
  [[nodiscard]] std::string_view detailText() const noexcept { return {detail.data()}; }

 private:
  static void copyText(char* dst, std::size_t cap, std::string_view src) noexcept {
    const std::size_t n = std::min(cap - 1, src.size());
    std::memcpy(dst, src.data(), n);
    dst[n] = '\0';
  }
};

static_assert(std::is_trivially_copyable_v<Event>);

}  // namespace aerobat::core
