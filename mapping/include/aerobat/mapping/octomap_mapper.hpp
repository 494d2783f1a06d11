#pragma once
/// \file octomap_mapper.hpp
/// The observed map: an OctoMap (Hornung et al. 2013; thesis §2.7, §6.2) fed with LIDAR
/// scans and the planar clouds of the stereo reconstruction, and the 2D slice of it the
/// planner works on (thesis §6.2: the 2.5D world is planned on an x-y map).
///
/// Occupancy is OctoMap's clamped log-odds sum, L(n | z_1:t) = L(n | z_1:t-1) + L(n | z_t)
/// (thesis eq. 2.5), with L = log(p_hit / (1 − p_hit)) for an endpoint and
/// log(p_miss / (1 − p_miss)) for a voxel a ray crossed; a voxel is occupied above p = 0.5.
///
/// Insertion (one update per voxel per scan, occupied wins — the semantics of
/// OcTree::insertPointCloud): every ray's voxels are collected with OcTree::computeRayKeys
/// into a free set, every endpoint that is a hit into an occupied set, the free set minus the
/// occupied set gets one miss each and the occupied set one hit each. We collect the keys
/// ourselves instead of calling insertPointCloud because a LIDAR scan says per beam whether it
/// hit (a beam at range_max hit nothing and carves free space only), which insertPointCloud can
/// only approximate with a range threshold; and so that LIDAR and stereo share one code path
/// (no per-scan octomap::Pointcloud copy; the key sets are kept, though their hash nodes are
/// still allocated per key).
///
/// 2.5D flattening (default, thesis §6.2 "the OctoMap is only built along the x and y
/// dimensions"): every ray is moved to the map plane z = plane_z_m before insertion, so the
/// tree holds one layer of voxels, a scan taken at 1.4 m and one at 1.7 m land on the same
/// cells, and the slice never loses walls seen from another height. With flatten = false the
/// rays keep their true heights (3D map) and the slice band picks what lies near the height
/// the caller asks for.
///
/// Thread safety: not thread-safe; one owner (the mapping task) calls everything. The slice it
/// returns is a value the caller copies into a MapSnapshot.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::mapping {

struct StereoCloud;

/// OctoMap parameters (defaults: OctoMap's own sensor model; resolution of the shipped worlds).
struct OctomapMapperOptions {
  double resolution_m = 0.1;  ///< voxel edge
  double hit_prob = 0.7;      ///< P(occupied | endpoint), > 0.5
  double miss_prob = 0.4;     ///< P(occupied | ray passed), < 0.5
  double clamp_min = 0.1192;  ///< lower probability clamp (OctoMap default)
  double clamp_max = 0.971;   ///< upper probability clamp (OctoMap default)
  bool flatten = true;        ///< move every ray to z = plane_z_m (2.5D map, see file comment)
  double plane_z_m = 1.5;     ///< the map plane when flattening (the missions' flight height)
  double slice_half_height_m = 0.2;  ///< slice band [z − h, z + h]
};

/// Geometry of the 2D slice: the map has the fixed extent of the world (the caller passes
/// the world's bounds); the cell size is the mapper's voxel size.
struct SliceGeometry {
  int width = 0;   ///< cells along x
  int height = 0;  ///< cells along y
  Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();  ///< outer corner of cell (0, 0), m
  friend bool operator==(const SliceGeometry&, const SliceGeometry&) = default;
};

/// What one insertion did (counts of voxel updates).
struct InsertStats {
  int rays = 0;
  int hits = 0;             ///< rays that ended on an obstacle
  int free_updates = 0;     ///< voxels given a miss
  int occupied_updates = 0; ///< voxels given a hit
};

class OctomapMapper {
 public:
  /// Throws std::invalid_argument for options out of range (MappingOptions::fromConfig
  /// validates them with file and key first).
  explicit OctomapMapper(const OctomapMapperOptions& options = {});
  ~OctomapMapper();
  OctomapMapper(const OctomapMapper&) = delete;
  OctomapMapper& operator=(const OctomapMapper&) = delete;
  OctomapMapper(OctomapMapper&&) noexcept;
  OctomapMapper& operator=(OctomapMapper&&) noexcept;

  /// Insert a planar LIDAR scan taken from a sensor at p_SinW with heading yaw_StoW (rad; the
  /// pose comes from the estimate: a scan carries none): beams at yaw_StoW + angle_min + k·increment;
  /// a beam shorter than range_max ends on a wall (the endpoint is moved 1 mm along the beam so
  /// that an exact face hit lands in the wall voxel, not the free one in front of it); a beam
  /// at range_max (or non-finite) carves free space only.
  InsertStats insertLidarScan(const core::LidarScan& scan, const Eigen::Vector3d& p_SinW, double yaw_StoW);
  /// Insert a stereo measurement (StereoReconstruction::process output): each obstacle
  /// point's voxel occupied, free space carved along the rays to the cloud's free ends.
  InsertStats insertStereoCloud(const StereoCloud& cloud);
  /// The common insertion: each hit's voxel occupied, free space carved from origin_W to each
  /// free end and — when carve_to_hits — to each hit. Flattened to the map plane when
  /// options.flatten.
  InsertStats insertRays(const Eigen::Vector3d& origin_W, std::span<const Eigen::Vector3d> hits_W,
                         std::span<const Eigen::Vector3d> free_ends_W, bool carve_to_hits = true);

  /// The 2D slice at height z_center_m (default: the map plane): a cell is occupied if any
  /// voxel of its column with its centre in [z − h, z + h] is occupied, else free if any such
  /// voxel is known free, else unknown (each cell reads the column of voxels holding its
  /// centre). Incremental: only cells whose voxels changed state since the last slice are
  /// recomputed (OctoMap change detection); a new geometry or height rebuilds it from the
  /// tree's leaves. The reference stays valid until the next call that changes the mapper.
  const OccupancyGrid2D& slice(const SliceGeometry& geometry, std::optional<double> z_center_m = std::nullopt);
  /// Cells recomputed by the last slice() (for tests and benchmarks).
  [[nodiscard]] std::size_t lastSliceCellsUpdated() const noexcept;

  /// Write the tree as an OctoMap binary file (map.bt, opens in octovis). Leaves the tree
  /// unchanged (as writeBinaryConst). Returns false when the file cannot be written.
  bool writeBinary(const std::filesystem::path& path) const;
  /// The same bytes into `out`; false when the stream failed.
  bool writeBinary(std::ostream& out) const;

  /// Occupancy of the voxel holding p_W: nullopt when unknown, else true when occupied.
  /// (The flattened map holds its voxels at plane_z_m.)
  [[nodiscard]] std::optional<bool> occupiedAt(const Eigen::Vector3d& p_W) const;
  /// Occupancy probability of the voxel holding p_W, or nullopt when unknown.
  [[nodiscard]] std::optional<double> probabilityAt(const Eigen::Vector3d& p_W) const;
  /// Number of leaves in the tree.
  [[nodiscard]] std::size_t leafCount() const;
  [[nodiscard]] const OctomapMapperOptions& options() const noexcept { return options_; }
  /// Forget everything (tree and slice).
  void clear();

 private:
  struct Impl;
  OctomapMapperOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerobat::mapping
