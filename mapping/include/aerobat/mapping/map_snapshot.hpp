#pragma once
/// \file map_snapshot.hpp
/// The map as planning sees it: an immutable bundle of occupancy grid and distance field,
/// built once per map update by the mapping task and handed over as
/// `std::shared_ptr<const MapSnapshot>` (DESIGN.md §4), so readers never lock and a plan
/// keeps the map it was made on alive for as long as it needs it.
///
/// The distance field is built with the snapshot (FieldBuild::kNow, the real-time default:
/// the mapping task pays for it on its own thread), or on the first distanceField() call
/// (kOnFirstUse: lockstep campaigns, where most of the 20 Hz snapshots are never planned on;
/// the field is the same bit for bit, built by whichever task asks first).

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include "aerobat/core/time.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::mapping {

/// When a snapshot's distance field is built (see the file comment).
enum class FieldBuild : std::uint8_t { kNow, kOnFirstUse };

class MapSnapshot {
 public:
  /// Freeze `grid` with its distance field (now, or on first use). Any thread may call it
  /// (it touches nothing shared); the mapping task does, once per update. Throws
  /// std::invalid_argument for an empty grid.
  [[nodiscard]] static std::shared_ptr<const MapSnapshot> build(OccupancyGrid2D grid, UnknownPolicy policy,
                                                                core::TimeNs t_sample_ns, std::uint64_t seq,
                                                                FieldBuild when = FieldBuild::kNow);

  [[nodiscard]] const OccupancyGrid2D& grid() const noexcept { return grid_; }
  /// The field of grid() under unknownPolicy(). Any thread; with kOnFirstUse the first call
  /// builds it (std::call_once: concurrent callers wait for that one build).
  [[nodiscard]] const DistanceField2D& distanceField() const;
  [[nodiscard]] UnknownPolicy unknownPolicy() const noexcept { return policy_; }
  /// Time of the newest sensor data folded into this map, monotonic ns.
  [[nodiscard]] core::TimeNs tSampleNs() const noexcept { return t_sample_ns_; }
  /// Map update counter of the producer.
  [[nodiscard]] std::uint64_t seq() const noexcept { return seq_; }

  MapSnapshot(const MapSnapshot&) = delete;
  MapSnapshot& operator=(const MapSnapshot&) = delete;

 private:
  MapSnapshot(OccupancyGrid2D grid, UnknownPolicy policy, core::TimeNs t_sample_ns, std::uint64_t seq,
              FieldBuild when);

  OccupancyGrid2D grid_;
  UnknownPolicy policy_;
  mutable std::once_flag field_once_;
  mutable std::optional<DistanceField2D> field_;
  core::TimeNs t_sample_ns_ = 0;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::mapping
