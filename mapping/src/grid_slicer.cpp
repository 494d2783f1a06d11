// OctomapMapper::slice: the 2D occupancy grid of the planner, read from the tree at the flight
// height band (thesis §6.2). Kept apart from insertion: it is the mapper's other half.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "octomap_mapper_impl.hpp"

namespace aerobat::mapping {
namespace {

/// z keys of the voxels whose centres lie in [z_lo, z_hi]; at least the voxel holding z_mid.
void bandKeys(const octomap::OcTree& tree, double z_lo, double z_hi, double z_mid, std::uint16_t& lo,
              std::uint16_t& hi) {
  constexpr double kEps = 1e-9;
  lo = tree.coordToKey(z_lo);
  if (tree.keyToCoord(lo) < z_lo - kEps) ++lo;
  hi = tree.coordToKey(z_hi);
  if (tree.keyToCoord(hi) > z_hi + kEps) --hi;
  if (lo > hi) lo = hi = tree.coordToKey(z_mid);
}

/// State of one cell from the voxel column holding its centre, within the band.
CellState columnState(const octomap::OcTree& tree, const Eigen::Vector2d& c, std::uint16_t kz_lo,
                      std::uint16_t kz_hi) {
  const octomap::key_type kx = tree.coordToKey(c.x());
  const octomap::key_type ky = tree.coordToKey(c.y());
  CellState s = CellState::kUnknown;
  for (unsigned kz = kz_lo; kz <= kz_hi; ++kz) {
    const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(kx, ky, static_cast<octomap::key_type>(kz)));
    if (node == nullptr) continue;
    if (tree.isNodeOccupied(node)) return CellState::kOccupied;
    s = CellState::kFree;
  }
  return s;
}

/// Rebuild every cell from the leaves that intersect the band (pruned leaves cover many cells).
std::size_t rebuild(const octomap::OcTree& tree, std::uint16_t kz_lo, std::uint16_t kz_hi, OccupancyGrid2D& grid) {
  const double res = grid.resolution();
  const Eigen::Vector2d lo = grid.minCorner();
  const Eigen::Vector2d hi = grid.maxCorner();
  octomap::OcTreeKey kmin;
  octomap::OcTreeKey kmax;
  if (!tree.coordToKeyChecked(lo.x(), lo.y(), tree.keyToCoord(kz_lo), kmin) ||
      !tree.coordToKeyChecked(hi.x(), hi.y(), tree.keyToCoord(kz_hi), kmax)) {
    throw std::invalid_argument("OctomapMapper::slice: the grid extends beyond the octree's range");
  }
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const double half = 0.5 * it.getSize();
    const octomap::point3d p = it.getCoordinate();
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    cellsWithCentreIn(p.x() - half, p.x() + half, grid.origin().x(), res, c0, c1);
    cellsWithCentreIn(p.y() - half, p.y() + half, grid.origin().y(), res, r0, r1);
    c0 = std::max(c0, 0);
    r0 = std::max(r0, 0);
    c1 = std::min(c1, grid.width());
    r1 = std::min(r1, grid.height());
    const bool occupied = tree.isNodeOccupied(*it);
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) {
        if (occupied) {
          grid.set(c, r, CellState::kOccupied);
        } else if (grid.at(c, r) == CellState::kUnknown) {
          grid.set(c, r, CellState::kFree);
        }
      }
    }
  }
  return static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
}

}  // namespace

const OccupancyGrid2D& OctomapMapper::slice(const SliceGeometry& geometry, std::optional<double> z_center_m) {
  Impl& m = *impl_;
  octomap::OcTree& tree = m.tree;
  const double z = z_center_m.value_or(options_.plane_z_m);
  const double h = options_.slice_half_height_m;
  std::uint16_t kz_lo = 0;
  std::uint16_t kz_hi = 0;
  bandKeys(tree, z - h, z + h, z, kz_lo, kz_hi);

  const bool same = m.geometry && *m.geometry == geometry && kz_lo == m.band_key_lo && kz_hi == m.band_key_hi;
  if (!same) {
    m.grid = OccupancyGrid2D(geometry.width, geometry.height, options_.resolution_m, geometry.origin_W);
    m.geometry = geometry;
    m.band_key_lo = kz_lo;
    m.band_key_hi = kz_hi;
    m.dirty_stamp.assign(m.grid.cells().size(), 0);
    m.stamp = 0;
    m.last_cells_updated = rebuild(tree, kz_lo, kz_hi, m.grid);
    tree.resetChangeDetection();
    return m.grid;
  }

  // Incremental: queue the cells whose centre lies in a voxel that changed state.
  if (++m.stamp == 0) {  // wrapped: old stamps could collide
    std::fill(m.dirty_stamp.begin(), m.dirty_stamp.end(), 0);
    m.stamp = 1;
  }
  m.dirty_cells.clear();
  const double res = options_.resolution_m;
  const double half = 0.5 * res;
  const Eigen::Vector2d& o = m.grid.origin();
  for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it) {
    const octomap::OcTreeKey& k = it->first;
    if (k[2] < kz_lo || k[2] > kz_hi) continue;
    const double x = tree.keyToCoord(k[0]);
    const double y = tree.keyToCoord(k[1]);
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    cellsWithCentreIn(x - half, x + half, o.x(), res, c0, c1);
    cellsWithCentreIn(y - half, y + half, o.y(), res, r0, r1);
    for (int r = std::max(r0, 0); r < std::min(r1, m.grid.height()); ++r) {
      for (int c = std::max(c0, 0); c < std::min(c1, m.grid.width()); ++c) {
        const std::size_t i = m.grid.index(c, r);
        if (m.dirty_stamp[i] == m.stamp) continue;
        m.dirty_stamp[i] = m.stamp;
        m.dirty_cells.push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  const int w = m.grid.width();
  for (const std::uint32_t i : m.dirty_cells) {
    const int c = static_cast<int>(i % static_cast<std::uint32_t>(w));
    const int r = static_cast<int>(i / static_cast<std::uint32_t>(w));
    m.grid.set(c, r, columnState(tree, m.grid.cellCenter(c, r), kz_lo, kz_hi));
  }
  m.last_cells_updated = m.dirty_cells.size();
  tree.resetChangeDetection();
  return m.grid;
}

std::size_t OctomapMapper::lastSliceCellsUpdated() const noexcept { return impl_->last_cells_updated; }

}  // namespace aerobat::mapping
