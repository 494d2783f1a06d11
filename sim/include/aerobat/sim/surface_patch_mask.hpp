#pragma once
/// \file surface_patch_mask.hpp
/// Which surface points of a feature-poor world keep their texture (wall_texture_options.hpp):
/// random S x S grid cells, each textured with probability F by a hash of the seed, the
/// surface (wall face, floor, ceiling) and the cell, plus the explicit patch cubes.
///
/// Thread safety: immutable after construction; queries are safe from any thread.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aerobat/sim/wall_texture_options.hpp"

namespace aerobat::sim {

class SurfacePatchMask {
 public:
  explicit SurfacePatchMask(const WallTextureOptions& options);

  /// False when everything is textured (F = 1): then no query is needed.
  [[nodiscard]] bool active() const noexcept { return active_; }

  /// A wall point: face `face_key` (RayHit2D::face_key), along-wall coordinate `wall_u`
  /// (RayHit2D::wall_u), world point p_W (its z is the height).
  [[nodiscard]] bool wallTextured(std::int64_t face_key, double wall_u, const Eigen::Vector3d& p_W) const noexcept {
    return !active_ || inPatch(p_W) || randomCell(kWallTag ^ static_cast<std::uint64_t>(face_key), wall_u, p_W.z());
  }
  /// A floor (ceiling = false) or ceiling (ceiling = true) point.
  [[nodiscard]] bool planeTextured(bool ceiling, const Eigen::Vector3d& p_W) const noexcept {
    return !active_ || inPatch(p_W) || randomCell(ceiling ? kCeilingTag : kFloorTag, p_W.x(), p_W.y());
  }

 private:
  static constexpr std::uint64_t kWallTag = 0x5741'4c4c'0000'0000ULL;     // surfaces hash apart
  static constexpr std::uint64_t kFloorTag = 0x464c'4f4f'5200'0001ULL;
  static constexpr std::uint64_t kCeilingTag = 0x4345'494c'0000'0002ULL;

  [[nodiscard]] bool inPatch(const Eigen::Vector3d& p_W) const noexcept;
  /// Is the grid cell containing (a, b) (surface coordinates, m) one of the textured ones?
  [[nodiscard]] bool randomCell(std::uint64_t surface, double a, double b) const noexcept;

  bool active_ = false;
  double fraction_ = 1.0;
  double inv_size_ = 2.0;  ///< 1 / S
  std::uint64_t seed_ = 1;
  std::vector<Eigen::Vector3d> patch_centres_W_;
  std::vector<double> patch_half_m_;
};

}  // namespace aerobat::sim
