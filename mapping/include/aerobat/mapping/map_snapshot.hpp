#pragma once
/// \file map_snapshot.hpp
/// The map as planning sees it: an immutable bundle of occupancy grid and distance field,
/// built once per map update by the mapping task and handed over as
/// `std::shared_ptr<const MapSnapshot>` (DESIGN.md §4), so readers never lock and a plan
/// keeps the map it was made on alive for as long as it needs it.

#include <cstdint>
#include <memory>

#include "aerobat/core/time.hpp"
#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::mapping {

class MapSnapshot {
 public:
  /// Build the distance field of `grid` and freeze both. Any thread may call it (it touches
  /// nothing shared); the mapping task does, once per update. Throws std::invalid_argument
  /// for an empty grid.
  [[nodiscard]] static std::shared_ptr<const MapSnapshot> build(OccupancyGrid2D grid, UnknownPolicy policy,
                                                                core::TimeNs t_sample_ns, std::uint64_t seq);

  [[nodiscard]] const OccupancyGrid2D& grid() const noexcept { return grid_; }
  [[nodiscard]] const DistanceField2D& distanceField() const noexcept { return field_; }
  /// Time of the newest sensor data folded into this map, monotonic ns.
  [[nodiscard]] core::TimeNs tSampleNs() const noexcept { return t_sample_ns_; }
  /// Map update counter of the producer.
  [[nodiscard]] std::uint64_t seq() const noexcept { return seq_; }

  MapSnapshot(const MapSnapshot&) = delete;
  MapSnapshot& operator=(const MapSnapshot&) = delete;

 private:
  MapSnapshot(OccupancyGrid2D grid, UnknownPolicy policy, core::TimeNs t_sample_ns, std::uint64_t seq);

  OccupancyGrid2D grid_;
  DistanceField2D field_;
  core::TimeNs t_sample_ns_ = 0;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::mapping
