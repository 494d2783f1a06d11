#pragma once
/// \file wall_texture_options.hpp
/// Feature-poor worlds (issue 17, thesis §5.3's open question): the world key
///
///   wall_texture: {patch_fraction: F, patch_size_m: S, seed: N, patches: [[x, y, z, size], ...]}
///
/// F = 1 (the default) is the full procedural texture of texture.hpp, rendered exactly as
/// without the key. F < 1 makes walls, floor and ceiling blank (a uniform grey: nothing for
/// FAST, KLT or block matching) except square S x S patches that keep their texture: the
/// surfaces are cut into an S grid (walls along their own length and height, floor and ceiling
/// in x, y) and each cell is textured with probability F, drawn from a hash of the seed, the
/// surface and the cell, so the patches are fixed in the world and the same on every run.
/// `patches` adds explicit textured regions: every surface point inside the axis-aligned cube
/// of side `size` centred at (x, y, z) keeps its texture (a patch centred on a wall face gives
/// a size x size square on it). With `patches` given, F defaults to 0 (only the patches).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/config.hpp"

namespace aerobat::sim {

/// An explicit textured region: the cube of side size_m centred at center_W.
struct TexturePatch {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double size_m = 1.0;
};

struct WallTextureOptions {
  double patch_fraction = 1.0;  ///< F: expected share of the surface area that keeps its texture
  double patch_size_m = 0.5;    ///< S: side of the random square patches, m
  std::uint32_t seed = 1;       ///< of the random patches (not the run seed)
  std::vector<TexturePatch> patches;  ///< explicit textured regions, in addition to the random ones

  /// Everything textured: today's worlds, rendered byte-identically.
  [[nodiscard]] bool full() const noexcept { return patch_fraction >= 1.0; }

  /// Read a `wall_texture` node (or a mission's override of it); absent keys keep `base`'s
  /// values, except that `patches` without `patch_fraction` sets F = 0. Validates with a
  /// ConfigError naming file and key: patch_fraction in [0, 1] (0 only with patches: else
  /// every surface would be blank), patch_size_m in (0, 100], seed in [0, 2^32 − 1], each
  /// patch [x, y, z, size] finite with size > 0, and no other keys.
  static WallTextureOptions fromConfig(const core::ConfigNode& node, const WallTextureOptions& base);
  /// Same over the defaults (a world file's own `wall_texture`).
  static WallTextureOptions fromConfig(const core::ConfigNode& node) { return fromConfig(node, WallTextureOptions()); }

  /// The invariants fromConfig establishes (for options built in code); throws
  /// core::ConfigError naming the field.
  void validate() const;

  /// One line for the start-up printout ("full texture" or the patch figures).
  [[nodiscard]] std::string describe() const;
};

}  // namespace aerobat::sim
