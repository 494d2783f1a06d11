#pragma once
/// \file fault_spec.hpp
/// One run-time fault as `--inject KIND:key=value:...` and the mission's `faults:` list spell
/// it (README, Faults):
///
///   camera_blackout:at=T:for=S      imu_spike:at=T:accel=A:gyro=G    imu_bias_step:at=T:accel=A:gyro=G
///   frame_delay:at=T:for=S:ms=M     lidar_dropout:at=T:for=S         planner_infeasible:at=T:cycles=K
///   sim_stall:at=T:ms=M
///
/// T and S in s of flight time (run time from the start), A in m/s², G in rad/s, M in ms. The
/// keys after the kind may come in any order; each is required once.

#include <string>
#include <vector>

#include "aerobat/core/fault_kind.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::core {

struct FaultSpec {
  FaultKind kind = FaultKind::kNone;
  TimeNs at_ns = 0;           ///< at=T: start, run time
  TimeNs for_ns = 0;          ///< for=S: duration (camera_blackout, frame_delay, lidar_dropout)
  double accel_mps2 = 0.0;    ///< accel=A: added to each accelerometer axis (imu_spike, imu_bias_step)
  double gyro_rad_s = 0.0;    ///< gyro=G: added to each gyro axis
  TimeNs delay_ns = 0;        ///< ms=M: the frames' delay (frame_delay), the extra step time (sim_stall)
  long cycles = 0;            ///< cycles=K: planning cycles whose plans are discarded

  /// The canonical spelling, e.g. "camera_blackout:at=8:for=1" (keys in the grammar's order).
  [[nodiscard]] std::string text() const;
  /// End of a fault with a duration (at + for); at for the others.
  [[nodiscard]] TimeNs endNs() const noexcept { return at_ns + for_ns; }
};

/// Parse one fault. Throws ConfigError "'TEXT': problem (expected KIND:...)" — the caller puts
/// where it came from in front (`--inject`, `MISSION.yaml: faults`).
[[nodiscard]] FaultSpec parseFault(const std::string& text);

/// The grammar of `kind`, e.g. "camera_blackout:at=T:for=S".
[[nodiscard]] std::string faultGrammar(FaultKind kind);

/// Every fault's grammar, "; "-separated (usage text, errors).
[[nodiscard]] std::string faultGrammars();

}  // namespace aerobat::core
