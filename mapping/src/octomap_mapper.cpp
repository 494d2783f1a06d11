#include "aerobat/mapping/octomap_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "aerobat/mapping/octree_binary.hpp"
#include "aerobat/mapping/stereo_reconstruction.hpp"
#include "octomap_mapper_impl.hpp"

namespace aerobat::mapping {
namespace {

/// A LIDAR range reading ends on a wall exactly on the cell face; moving the endpoint this far
/// along the beam puts it inside the wall voxel instead of on the boundary of the free voxel in
/// front of it (floor() of a face coordinate picks the cell beyond or before it by rounding).
constexpr double kFaceNudgeM = 1e-3;

void validate(const OctomapMapperOptions& o) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("OctomapMapperOptions: " + what); };
  if (!(o.resolution_m > 0.0 && o.resolution_m <= 10.0)) fail("resolution_m must be in (0, 10]");
  if (!(o.hit_prob > 0.5 && o.hit_prob < 1.0)) fail("hit_prob must be in (0.5, 1)");
  if (!(o.miss_prob > 0.0 && o.miss_prob < 0.5)) fail("miss_prob must be in (0, 0.5)");
  if (!(o.clamp_min > 0.0 && o.clamp_min < 0.5)) fail("clamp_min must be in (0, 0.5)");
  if (!(o.clamp_max > 0.5 && o.clamp_max < 1.0)) fail("clamp_max must be in (0.5, 1)");
  if (!(o.slice_half_height_m >= 0.0)) fail("slice_half_height_m must be >= 0");
  if (!std::isfinite(o.plane_z_m)) fail("plane_z_m must be finite");
}

octomap::point3d toOcto(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

}  // namespace

OctomapMapper::OctomapMapper(const OctomapMapperOptions& options) : options_(options) {
  validate(options_);
  impl_ = std::make_unique<Impl>(options_.resolution_m);
  octomap::OcTree& t = impl_->tree;
  t.setProbHit(options_.hit_prob);
  t.setProbMiss(options_.miss_prob);
  t.setClampingThresMin(options_.clamp_min);
  t.setClampingThresMax(options_.clamp_max);
  t.setOccupancyThres(0.5);
  t.enableChangeDetection(true);  // the incremental slice reads the changed keys
  impl_->free_keys.rehash(4096);  // tr1::unordered_set: no reserve()
  impl_->occupied_keys.rehash(512);
  impl_->hits_W.reserve(core::LidarScan::kMaxBeams);
  impl_->free_ends_W.reserve(core::LidarScan::kMaxBeams);
}

OctomapMapper::~OctomapMapper() = default;
OctomapMapper::OctomapMapper(OctomapMapper&&) noexcept = default;
OctomapMapper& OctomapMapper::operator=(OctomapMapper&&) noexcept = default;

InsertStats OctomapMapper::insertLidarScan(const core::LidarScan& scan, const Eigen::Vector3d& p_SinW,
                                           double yaw_StoW) {
  Impl& m = *impl_;
  m.hits_W.clear();
  m.free_ends_W.clear();
  const int n = std::min(scan.beam_count, core::LidarScan::kMaxBeams);
  const double r_max = scan.range_max;
  for (int k = 0; k < n; ++k) {
    const double a = yaw_StoW + scan.angle_min + k * scan.angle_increment;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    const double r = scan.ranges[static_cast<std::size_t>(k)];
    if (std::isfinite(r) && r > 0.0 && r < r_max) {
      m.hits_W.push_back(p_SinW + (r + kFaceNudgeM) * dir);
    } else if ((std::isnan(r) || r >= r_max) && r_max > 0.0) {
      m.free_ends_W.push_back(p_SinW + r_max * dir);  // max range (or no return): nothing hit
    }
    // r <= 0: the sensor is inside a wall (or a bad reading); the beam says nothing.
  }
  return insertRays(p_SinW, m.hits_W, m.free_ends_W);
}

InsertStats OctomapMapper::insertStereoCloud(const StereoCloud& cloud) {
  return insertRays(cloud.origin_W, cloud.hits_W, cloud.free_ends_W, /*carve_to_hits=*/false);
}

InsertStats OctomapMapper::insertRays(const Eigen::Vector3d& origin_W, std::span<const Eigen::Vector3d> hits_W,
                                      std::span<const Eigen::Vector3d> free_ends_W, bool carve_to_hits) {
  Impl& m = *impl_;
  octomap::OcTree& tree = m.tree;
  m.free_keys.clear();
  m.occupied_keys.clear();
  const auto place = [&](const Eigen::Vector3d& p) {
    octomap::point3d q = toOcto(p);
    if (options_.flatten) q.z() = static_cast<float>(options_.plane_z_m);
    return q;
  };
  const octomap::point3d origin = place(origin_W);
  InsertStats stats;
  for (const Eigen::Vector3d& h : hits_W) {
    const octomap::point3d end = place(h);
    if (carve_to_hits && tree.computeRayKeys(origin, end, m.ray)) m.free_keys.insert(m.ray.begin(), m.ray.end());
    octomap::OcTreeKey key;
    if (tree.coordToKeyChecked(end, key)) m.occupied_keys.insert(key);
    stats.rays += carve_to_hits ? 1 : 0;
    ++stats.hits;
  }
  for (const Eigen::Vector3d& f : free_ends_W) {
    if (tree.computeRayKeys(origin, place(f), m.ray)) m.free_keys.insert(m.ray.begin(), m.ray.end());
    ++stats.rays;
  }
  // One update per voxel per scan; a voxel that is some ray's endpoint is a hit even if
  // another ray of the same scan crossed it (OcTree::computeUpdate does the same).
  for (const octomap::OcTreeKey& k : m.free_keys) {
    if (m.occupied_keys.count(k) != 0) continue;
    tree.updateNode(k, false);
    ++stats.free_updates;
  }
  for (const octomap::OcTreeKey& k : m.occupied_keys) {
    tree.updateNode(k, true);
    ++stats.occupied_updates;
  }
  return stats;
}

bool OctomapMapper::writeBinary(const std::filesystem::path& path) const {
  std::ofstream out(path, std::ios::binary);
  return out && writeBinary(out);
}

bool OctomapMapper::writeBinary(std::ostream& out) const { return writeOcTreeBinary(impl_->tree, out); }

std::optional<bool> OctomapMapper::occupiedAt(const Eigen::Vector3d& p_W) const {
  const octomap::OcTreeNode* node = impl_->tree.search(toOcto(p_W));
  if (node == nullptr) return std::nullopt;
  return impl_->tree.isNodeOccupied(node);
}

std::optional<double> OctomapMapper::probabilityAt(const Eigen::Vector3d& p_W) const {
  const octomap::OcTreeNode* node = impl_->tree.search(toOcto(p_W));
  if (node == nullptr) return std::nullopt;
  return node->getOccupancy();
}

std::size_t OctomapMapper::leafCount() const { return impl_->tree.getNumLeafNodes(); }

void OctomapMapper::clear() {
  impl_->tree.clear();
  impl_->tree.resetChangeDetection();
  impl_->geometry.reset();
  impl_->grid = OccupancyGrid2D();
  impl_->last_cells_updated = 0;
}

}  // namespace aerobat::mapping
