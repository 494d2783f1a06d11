#pragma once
/// \file fault_kind.hpp
/// The run-time faults `--inject` and the mission's `faults:` key inject (fault_spec.hpp), by
/// name. A `fault` event (event.hpp) names its kind and whether the fault starts or ends.

#include <array>
#include <cstdint>
#include <string_view>

#include "aerobat/core/enum_names.hpp"

namespace aerobat::core {

enum class FaultKind : std::uint8_t {
  kNone,
  kCameraBlackout,     ///< the stereo camera delivers black frames
  kImuSpike,           ///< one IMU sample carries an added accel/gyro error
  kImuBiasStep,        ///< every IMU sample from then on carries an added bias
  kFrameDelay,         ///< stereo frames reach their consumers late
  kLidarDropout,       ///< the LIDAR delivers no scans
  kPlannerInfeasible,  ///< the planner's results are treated as infeasible
  kSimStall,           ///< the sim task's step takes longer, once
};

/// Whether a fault event marks the start or the end of the fault.
enum class FaultPhase : std::uint8_t { kStart, kEnd };

inline constexpr std::array<EnumName<FaultKind>, 7> kFaultKindNames{{
    {FaultKind::kCameraBlackout, "camera_blackout"},
    {FaultKind::kImuSpike, "imu_spike"},
    {FaultKind::kImuBiasStep, "imu_bias_step"},
    {FaultKind::kFrameDelay, "frame_delay"},
    {FaultKind::kLidarDropout, "lidar_dropout"},
    {FaultKind::kPlannerInfeasible, "planner_infeasible"},
    {FaultKind::kSimStall, "sim_stall"},
}};

[[nodiscard]] constexpr std::string_view name(FaultKind v) noexcept {
  return v == FaultKind::kNone ? "none" : enumName(kFaultKindNames, v);
}
[[nodiscard]] constexpr std::string_view name(FaultPhase v) noexcept { return v == FaultPhase::kStart ? "start" : "end"; }

}  // namespace aerobat::core
