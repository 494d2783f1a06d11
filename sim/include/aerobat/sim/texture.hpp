#pragma once
/// \file texture.hpp
/// Procedural, deterministic surface textures for the stereo renderer: brick walls (thesis
/// Fig. 5.1: mortar lines, per-brick intensity, stains and fine grain), a tiled floor and a
/// panelled ceiling. Each is a tiling greyscale image with a mip pyramid, sampled in metres
/// with bilinear filtering at the level matching the pixel footprint, so distant surfaces
/// do not alias.
///
/// Thread safety: immutable after construction; sampling is safe from any thread.

#include <cmath>
#include <cstdint>
#include <vector>

namespace aerobat::sim {

/// One tiling texture with its mip pyramid (2x2 box filter per level).
class Texture {
 public:
  struct Level {
    int width = 0;
    int height = 0;
    double texel_m = 0.0;      ///< size of one texel, m
    double inv_texel = 0.0;    ///< 1 / texel_m
    std::vector<float> texels;  ///< row-major, grey levels 0..255

    /// Texel index and fraction of coordinate `m` (metres) along an axis of n = mask + 1
    /// texels (a power of two), wrapped: i0, i1 = i0 + 1 (wrapped), and the weight of i1.
    static void wrap(double m, double inv_texel, int mask, int& i0, int& i1, float& frac) noexcept {
      const double x = m * inv_texel - 0.5;
      double f = std::floor(x);
      frac = static_cast<float>(x - f);
      if (!(std::abs(f) < 1e15)) f = 0.0;  // far outside any world (or NaN): any texel will do
      const auto i = static_cast<std::int64_t>(f);
      i0 = static_cast<int>(i & mask);
      i1 = (i0 + 1) & mask;
    }
    [[nodiscard]] int maskX() const noexcept { return width - 1; }
    [[nodiscard]] int maskY() const noexcept { return height - 1; }
    [[nodiscard]] const float* row(int y) const noexcept {
      return texels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    }
    /// Bilinear blend of the texels (x0|x1, y0|y1) with weights ax, ay of x1, y1.
    [[nodiscard]] float blend(int x0, int x1, float ax, const float* r0, const float* r1, float ay) const noexcept {
      const float top = r0[x0] + ax * (r0[x1] - r0[x0]);
      const float bottom = r1[x0] + ax * (r1[x1] - r1[x0]);
      return top + ay * (bottom - top);
    }
  };

  /// `base` is width x height texels of size texel_m; both sizes must be powers of two
  /// (wrapping is a bit mask; throws std::invalid_argument otherwise). Mips go down to 1 texel
  /// along the shorter side.
  Texture(int width, int height, double texel_m, std::vector<float> base);

  [[nodiscard]] int levels() const noexcept { return static_cast<int>(levels_.size()); }
  [[nodiscard]] const Level& level(int l) const noexcept { return levels_[static_cast<std::size_t>(l)]; }
  /// Period of the tiling, m.
  [[nodiscard]] double periodU() const noexcept { return levels_[0].width * levels_[0].texel_m; }
  [[nodiscard]] double periodV() const noexcept { return levels_[0].height * levels_[0].texel_m; }
  /// Mean grey level of the base texture (the blank of feature-poor surfaces).
  [[nodiscard]] float mean() const noexcept;
  /// Mip level whose texel best matches a footprint of `footprint_m` per pixel.
  [[nodiscard]] int levelFor(double footprint_m) const noexcept;
  /// Bilinear sample at (u, v) metres, wrapping, at mip level `l`.
  [[nodiscard]] float sample(double u_m, double v_m, int l) const noexcept {
    const Level& lv = levels_[static_cast<std::size_t>(l)];
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    float ax = 0.0F, ay = 0.0F;
    Level::wrap(u_m, lv.inv_texel, lv.maskX(), x0, x1, ax);
    Level::wrap(v_m, lv.inv_texel, lv.maskY(), y0, y1, ay);
    return lv.blend(x0, x1, ax, lv.row(y0), lv.row(y1), ay);
  }

 private:
  std::vector<Level> levels_;
};

/// The three textures of a world; built once (a few ms), shared by both cameras.
struct SurfaceTextures {
  Texture wall;
  Texture floor;
  Texture ceiling;

  /// Deterministic: the same textures on every machine and run.
  static SurfaceTextures make();
};

}  // namespace aerobat::sim
