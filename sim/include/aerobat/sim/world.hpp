#pragma once
/// \file world.hpp
/// The true 2.5D world: a 2D occupancy grid extruded from the floor (z = 0) to the ceiling
/// (z = wall_height), loaded from a ROS map_server YAML + PGM (DESIGN.md §3), with exact
/// geometric queries (occupancy, signed distance, collision, ray casts) for the sensor models,
/// the collision check and the truth-map consumers.
///
/// Grid convention: cell (ix, iy) covers x in [origin.x + ix*res, origin.x + (ix+1)*res) and
/// y in [origin.y + iy*res, origin.y + (iy+1)*res). `occupancy()` is row-major with row iy = 0
/// at y = origin.y (the *bottom* of the PGM picture, which map_server stores top row first).
/// Everything outside the grid counts as occupied, so every world is closed.
///
/// Thread safety: a World is immutable after construction; all const methods may be called
/// from any thread concurrently.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/config.hpp"
#include "aerobat/sim/wall_texture_options.hpp"

namespace aerobat::sim {

/// What a 3D ray hit.
enum class Surface : std::uint8_t { kNone, kWall, kFloor, kCeiling };

/// Result of a planar ray cast against the walls.
struct RayHit2D {
  bool hit = false;
  double distance = 0.0;  ///< m along the ray; max_range when nothing was hit
  Eigen::Vector2d point_W = Eigen::Vector2d::Zero();   ///< hit point, exactly on the cell face
  Eigen::Vector2d normal_W = Eigen::Vector2d::Zero();  ///< unit face normal, towards the ray origin
  int cell_x = 0;  ///< occupied cell hit (may lie outside the grid: the closed border)
  int cell_y = 0;
  /// Along-wall coordinate of the hit, m: increases to the right of a viewer facing the wall,
  /// so textures are never mirrored.
  double wall_u = 0.0;
  /// Identifies the grid line and side of the face hit (same value along one straight wall).
  std::int64_t face_key = 0;
};

/// Result of a 3D ray cast against walls, floor and ceiling.
struct RayHit3D {
  Surface surface = Surface::kNone;
  double distance = 0.0;  ///< m along the (normalised) ray; max_range when nothing was hit
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< unit, towards the ray origin
  double wall_u = 0.0;         ///< walls: along-wall coordinate (see RayHit2D); height is point_W.z()
  std::int64_t face_key = 0;   ///< walls only
};

/// The true world. Build with loadFile() (map_server YAML) or fromOccupancy() (tests, tools).
class World {
 public:
  /// Load a map_server YAML (`image`, `resolution`, `origin`, `negate`, `occupied_thresh`,
  /// `free_thresh`, optional `mode`: trinary|scale) plus `wall_height` and optional
  /// `landmarks` ([[x, y, z], ...]), `description` and `wall_texture` (wall_texture_options.hpp;
  /// explicit patches must lie in the world). Pixels map to occupancy as map_server
  /// does: p = (maxval - v) / maxval (or v / maxval with negate), occupied if
  /// p > occupied_thresh, free if p < free_thresh, unknown otherwise; unknown counts as
  /// occupied in the true world. Throws core::ConfigError naming the file and key.
  static World loadFile(const std::filesystem::path& yaml_path);
  /// Same, from an already loaded YAML node (paths resolve relative to its file).
  static World fromConfig(const core::ConfigNode& cfg);

  /// Build from occupancy flags (row-major, row 0 at y = origin.y, non-zero = occupied).
  /// Throws core::ConfigError on inconsistent sizes or values; `source` names it in errors.
  static World fromOccupancy(int width, int height, double resolution, const Eigen::Vector2d& origin_W,
                             std::vector<std::uint8_t> occupied, double wall_height,
                             std::vector<Eigen::Vector3d> landmarks_W = {}, std::string source = "<memory>");

  // --- grid access (for mapping / planning, which build their own grids from it) ---
  [[nodiscard]] int width() const noexcept { return width_; }    ///< cells along x
  [[nodiscard]] int height() const noexcept { return height_; }  ///< cells along y
  [[nodiscard]] double resolution() const noexcept { return res_; }  ///< m per cell
  [[nodiscard]] const Eigen::Vector2d& origin() const noexcept { return origin_W_; }  ///< corner of cell (0, 0)
  [[nodiscard]] double wallHeight() const noexcept { return wall_height_; }           ///< m; ceiling height
  [[nodiscard]] Eigen::Vector2d boundsMin() const noexcept { return origin_W_; }
  [[nodiscard]] Eigen::Vector2d boundsMax() const noexcept {
    return origin_W_ + res_ * Eigen::Vector2d(static_cast<double>(width_), static_cast<double>(height_));
  }
  /// 1 = occupied (incl. unknown pixels), 0 = free; row-major, row 0 at y = origin.y.
  [[nodiscard]] const std::vector<std::uint8_t>& occupancy() const noexcept { return occ_; }
  /// Occupancy of a cell; true outside the grid.
  [[nodiscard]] bool cellOccupied(int ix, int iy) const noexcept {
    return ix < 0 || iy < 0 || ix >= width_ || iy >= height_ || occ_[index(ix, iy)] != 0;
  }
  /// The cell containing x (floor); may be outside [0, width).
  [[nodiscard]] int cellX(double x) const noexcept;
  [[nodiscard]] int cellY(double y) const noexcept;
  [[nodiscard]] Eigen::Vector2d cellCenter(int ix, int iy) const noexcept {
    return origin_W_ + res_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  /// Landmarks (points on walls) in W, in file order; the index is the landmark id.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& landmarks() const noexcept { return landmarks_W_; }
  /// How walls, floor and ceiling are textured (full texture unless the world or a mission
  /// makes it feature-poor).
  [[nodiscard]] const WallTextureOptions& wallTexture() const noexcept { return wall_texture_; }
  /// A copy of this world with another texture (a mission's `world_texture` override).
  /// Throws core::ConfigError when `texture` fails WallTextureOptions::validate().
  [[nodiscard]] World withWallTexture(WallTextureOptions texture) const;
  /// File (or name) the world came from.
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// One-line summary for the start-up printout.
  [[nodiscard]] std::string describe() const;

  // --- exact geometric queries ---
  /// Is the point inside a wall (or outside the grid)?
  [[nodiscard]] bool occupied(double x, double y) const noexcept { return cellOccupied(cellX(x), cellY(y)); }
  /// 3D occupancy: walls, plus everything at or below the floor and at or above the ceiling.
  [[nodiscard]] bool occupied(const Eigen::Vector3d& p_W) const noexcept;
  /// Exact Euclidean distance from (x, y) to the nearest occupied cell (its boundary) when in
  /// free space, minus the distance to the nearest free cell when inside a wall. m.
  [[nodiscard]] double signedDistance(double x, double y) const noexcept;
  /// Exact signed distance in 3D to walls, floor and ceiling (positive in free space).
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& p_W) const noexcept;
  /// Does a sphere of `radius` (m) centred at p_W touch walls, floor or ceiling? Exact:
  /// true iff signedDistance(p_W) < radius.
  [[nodiscard]] bool collides(const Eigen::Vector3d& p_W, double radius) const noexcept;

  /// Planar ray cast against cell boundaries (exact grid DDA). `angle` in rad from +x, CCW.
  /// A ray starting inside a wall hits at distance 0.
  [[nodiscard]] RayHit2D raycast2D(const Eigen::Vector2d& origin_W, double angle, double max_range) const noexcept;
  /// Same with a unit direction vector.
  [[nodiscard]] RayHit2D raycast2D(const Eigen::Vector2d& origin_W, const Eigen::Vector2d& dir_W,
                                   double max_range) const noexcept;
  /// 3D ray cast against walls, floor (z = 0) and ceiling (z = wall_height). `dir_W` need not
  /// be normalised; distances are along the normalised direction.
  [[nodiscard]] RayHit3D raycast3D(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                   double max_range) const noexcept;

  /// Length of the grid diagonal, m: an upper bound on any ray inside the world.
  [[nodiscard]] double diagonal() const noexcept;

 private:
  World() = default;
  void buildDistanceTables();
  [[nodiscard]] std::size_t index(int ix, int iy) const noexcept {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  /// Distance from (x, y) in cell (ix, iy) to the nearest cell whose occupancy is `target`.
  [[nodiscard]] double distanceToNearest(double x, double y, int ix, int iy, bool target) const noexcept;
  [[nodiscard]] double rowDistanceX(double x, int ix, int row, bool target) const noexcept;

  int width_ = 0;
  int height_ = 0;
  double res_ = 0.0;
  Eigen::Vector2d origin_W_ = Eigen::Vector2d::Zero();
  double wall_height_ = 0.0;
  std::vector<std::uint8_t> occ_;
  std::vector<Eigen::Vector3d> landmarks_W_;
  WallTextureOptions wall_texture_;
  std::string source_;
  // Per row: nearest occupied / free column at or left of / right of each column (-1 or
  // width_ when none). In one row the distance to a cell grows with its column distance, so
  // these four tables make the exact signed distance a walk over rows only.
  std::vector<std::int32_t> occ_left_, occ_right_, free_left_, free_right_;
};

}  // namespace aerobat::sim
