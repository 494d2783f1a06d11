#pragma once
/// \file modes.hpp
/// The mission's modes (STYLE.md rule 12: modes are types), each an enum parsed once at load
/// with ConfigNode::getEnum(key, fallback, kXNames) and printed with name(). The name tables
/// are the one place the YAML spellings live (DESIGN.md §5).

#include <array>
#include <cstdint>
#include <string_view>

#include "aerobat/core/enum_names.hpp"

namespace aerobat::core {

/// `sensor`: what builds the observed map (and feeds nothing else).
enum class SensorKind : std::uint8_t { kLidar, kStereo };
/// `map`: the true world's occupancy, or a map built in flight.
enum class MapMode : std::uint8_t { kKnown, kObserved };
/// `estimator`: truth pass-through, IMU dead reckoning, or S-UKF-LG stereo VIO.
enum class EstimatorKind : std::uint8_t { kTruth, kImu, kUkf };
/// `--clock`: the executor that runs the tasks (DESIGN.md §4).
enum class ClockKind : std::uint8_t { kRealtime, kLockstep };
/// How a flight ended (summary.json `outcome`, DESIGN.md §5); kRunning while it flies.
/// kIncomplete: the run died before it ended (rebuilt by `aerobat summarize` from its recording).
enum class Outcome : std::uint8_t { kRunning, kReached, kCollided, kTimeout, kAborted, kIncomplete };

inline constexpr std::array<EnumName<SensorKind>, 2> kSensorKindNames{{
    {SensorKind::kLidar, "lidar"}, {SensorKind::kStereo, "stereo"}}};
inline constexpr std::array<EnumName<MapMode>, 2> kMapModeNames{{
    {MapMode::kKnown, "known"}, {MapMode::kObserved, "observed"}}};
inline constexpr std::array<EnumName<EstimatorKind>, 3> kEstimatorKindNames{{
    {EstimatorKind::kTruth, "truth"}, {EstimatorKind::kImu, "imu"}, {EstimatorKind::kUkf, "ukf"}}};
inline constexpr std::array<EnumName<ClockKind>, 2> kClockKindNames{{
    {ClockKind::kRealtime, "realtime"}, {ClockKind::kLockstep, "lockstep"}}};
inline constexpr std::array<EnumName<Outcome>, 6> kOutcomeNames{{{Outcome::kRunning, "running"},
                                                                  {Outcome::kReached, "reached"},
                                                                  {Outcome::kCollided, "collided"},
                                                                  {Outcome::kTimeout, "timeout"},
                                                                  {Outcome::kAborted, "aborted"},
                                                                  {Outcome::kIncomplete, "incomplete"}}};

[[nodiscard]] constexpr std::string_view name(SensorKind v) noexcept { return enumName(kSensorKindNames, v); }
[[nodiscard]] constexpr std::string_view name(MapMode v) noexcept { return enumName(kMapModeNames, v); }
[[nodiscard]] constexpr std::string_view name(EstimatorKind v) noexcept { return enumName(kEstimatorKindNames, v); }
[[nodiscard]] constexpr std::string_view name(ClockKind v) noexcept { return enumName(kClockKindNames, v); }
[[nodiscard]] constexpr std::string_view name(Outcome v) noexcept { return enumName(kOutcomeNames, v); }

}  // namespace aerobat::core
