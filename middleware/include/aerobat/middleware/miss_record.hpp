#pragma once
/// \file miss_record.hpp
/// One timing fault of one cycle, sent by an executor thread to the DeadlineMonitor through
/// the task's own SpscQueue (so every miss keeps its cycle index, and the executor never
/// formats text or blocks).

#include <cstdint>
#include <type_traits>

#include "aerobat/core/time.hpp"

namespace aerobat::middleware {

struct MissRecord {
  enum class Kind : std::uint8_t {
    kDeadlineMiss,  ///< the cycle's execution ended after release + deadline
    kOverrun,       ///< the cycle ran past later releases, which were skipped
  };
  Kind kind = Kind::kDeadlineMiss;
  std::uint64_t cycle = 0;        ///< 1-based cycle index of the step concerned
  core::TimeNs t_release_ns = 0;  ///< its scheduled release (run time)
  core::TimeNs exec_ns = 0;       ///< its execution time, start to end
  core::TimeNs response_ns = 0;   ///< release to end of execution
  core::TimeNs deadline_ns = 0;   ///< the task's relative deadline
  std::uint64_t skipped = 0;      ///< releases skipped (kOverrun)
};

static_assert(std::is_trivially_copyable_v<MissRecord>);

}  // namespace aerobat::middleware
