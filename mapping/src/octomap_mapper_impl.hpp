#pragma once
/// \file octomap_mapper_impl.hpp
/// Private state of OctomapMapper, shared by its insertion (octomap_mapper.cpp) and slicing
/// (grid_slicer.cpp) halves. Not installed: OctoMap stays out of the public headers.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "aerobat/mapping/occupancy_grid.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"

namespace aerobat::mapping {

struct OctomapMapper::Impl {
  explicit Impl(double resolution_m) : tree(resolution_m) {}

  octomap::OcTree tree;
  // Insertion scratch, reused across scans (cleared, never shrunk).
  octomap::KeySet free_keys;
  octomap::KeySet occupied_keys;
  octomap::KeyRay ray;
  std::vector<Eigen::Vector3d> hits_W;
  std::vector<Eigen::Vector3d> free_ends_W;

  // Slice state.
  std::optional<SliceGeometry> geometry;
  std::uint16_t band_key_lo = 0;  ///< z keys of the band, inclusive
  std::uint16_t band_key_hi = 0;
  OccupancyGrid2D grid;
  std::vector<std::uint32_t> dirty_stamp;  ///< per cell: stamp of the slice that last queued it
  std::uint32_t stamp = 0;
  std::vector<std::uint32_t> dirty_cells;  ///< flat cell indices queued for this slice
  std::size_t last_cells_updated = 0;
};

/// Range [first, last) of grid columns (or rows) whose cell centres lie in [lo, hi), for a
/// grid axis starting at `origin` with cell size `res` (not clamped to the grid).
inline void cellsWithCentreIn(double lo, double hi, double origin, double res, int& first, int& last) noexcept {
  first = static_cast<int>(std::ceil((lo - origin) / res - 0.5));
  last = static_cast<int>(std::ceil((hi - origin) / res - 0.5));
}

}  // namespace aerobat::mapping
