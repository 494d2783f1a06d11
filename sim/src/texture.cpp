#include "aerobat/sim/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerobat::sim {
namespace {

/// Integer hash (lowbias32 by C. Wellons) of a lattice point and a salt -> [0, 1).
double hash01(int x, int y, std::uint32_t salt) noexcept {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343U ^ static_cast<std::uint32_t>(y) * 0xd8163841U ^
                    salt * 0xcb1ab31fU;
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return static_cast<double>(h) * 0x1.0p-32;
}

/// Smooth value noise in [-1, 1] on a lattice of `cell` texels, tiling over w x h texels
/// (w and h multiples of cell).
double valueNoise(int x, int y, int cell, int w, int h, std::uint32_t salt) noexcept {
  const int nx = w / cell;
  const int ny = h / cell;
  const int cx = x / cell;
  const int cy = y / cell;
  const double fx = (x % cell + 0.5) / cell;
  const double fy = (y % cell + 0.5) / cell;
  const double sx = fx * fx * (3.0 - 2.0 * fx);
  const double sy = fy * fy * (3.0 - 2.0 * fy);
  auto lattice = [&](int i, int j) { return 2.0 * hash01(i % nx, j % ny, salt) - 1.0; };
  const double a = lattice(cx, cy) + sx * (lattice(cx + 1, cy) - lattice(cx, cy));
  const double b = lattice(cx, cy + 1) + sx * (lattice(cx + 1, cy + 1) - lattice(cx, cy + 1));
  return a + sy * (b - a);
}

/// Fine grain in [-1, 1].
double grain(int x, int y, std::uint32_t salt) noexcept { return 2.0 * hash01(x, y, salt) - 1.0; }

// Wall: running-bond bricks 0.30 x 0.075 m (incl. ~1 cm mortar), texel 0.9375 cm,
// tile 32 bricks x 64 courses = 9.6 x 4.8 m.
constexpr int kBrickLen = 32;
constexpr int kCourse = 8;
constexpr int kWallW = 32 * kBrickLen;
constexpr int kWallH = 64 * kCourse;
constexpr double kWallTexel = 0.3 / kBrickLen;

Texture makeWall() {
  std::vector<float> t(static_cast<std::size_t>(kWallW) * kWallH);
  for (int y = 0; y < kWallH; ++y) {
    const int course = y / kCourse;
    const int shifted_base = (course % 2) * (kBrickLen / 2);
    for (int x = 0; x < kWallW; ++x) {
      const int shifted = x + shifted_base;
      const int brick = (shifted / kBrickLen) % (kWallW / kBrickLen);
      const bool mortar = y % kCourse == 0 || shifted % kBrickLen == 0;
      const double stain = 22.0 * valueNoise(x, y, 64, kWallW, kWallH, 11);
      double v = 0.0;
      if (mortar) {
        v = 178.0 + 0.5 * stain + 8.0 * grain(x, y, 12);
      } else {
        const double brick_base = 72.0 + 75.0 * hash01(brick, course, 13);
        v = brick_base + stain + 9.0 * valueNoise(x, y, 4, kWallW, kWallH, 14) + 8.0 * grain(x, y, 15);
      }
      t[static_cast<std::size_t>(y) * kWallW + static_cast<std::size_t>(x)] = static_cast<float>(v);
    }
  }
  return {kWallW, kWallH, kWallTexel, std::move(t)};
}

// Floor: 0.5 m tiles with 3 cm grout, texel 3.125 cm, tile 16 x 16 tiles = 8 x 8 m.
constexpr int kTile = 16;
constexpr int kFloorN = 16 * kTile;
constexpr double kFloorTexel = 0.5 / kTile;

Texture makeFloor() {
  std::vector<float> t(static_cast<std::size_t>(kFloorN) * kFloorN);
  for (int y = 0; y < kFloorN; ++y) {
    for (int x = 0; x < kFloorN; ++x) {
      const bool grout = x % kTile == 0 || y % kTile == 0;
      const double large = 14.0 * valueNoise(x, y, 64, kFloorN, kFloorN, 21);
      double v = 0.0;
      if (grout) {
        v = 42.0 + 0.5 * large + 6.0 * grain(x, y, 22);
      } else {
        v = 88.0 + 50.0 * hash01(x / kTile, y / kTile, 23) + large +
            12.0 * valueNoise(x, y, 4, kFloorN, kFloorN, 24) + 10.0 * grain(x, y, 25);
      }
      t[static_cast<std::size_t>(y) * kFloorN + static_cast<std::size_t>(x)] = static_cast<float>(v);
    }
  }
  return {kFloorN, kFloorN, kFloorTexel, std::move(t)};
}

// Ceiling: 0.6 m acoustic panels with 2 cm seams and dark speckles, texel 1.875 cm,
// tile 8 x 8 panels = 4.8 x 4.8 m.
constexpr int kPanel = 32;
constexpr int kCeilN = 8 * kPanel;
constexpr double kCeilTexel = 0.6 / kPanel;

Texture makeCeiling() {
  std::vector<float> t(static_cast<std::size_t>(kCeilN) * kCeilN);
  for (int y = 0; y < kCeilN; ++y) {
    for (int x = 0; x < kCeilN; ++x) {
      const bool seam = x % kPanel == 0 || y % kPanel == 0;
      double v = 0.0;
      if (seam) {
        v = 120.0 + 6.0 * grain(x, y, 31);
      } else {
        v = 192.0 + 24.0 * hash01(x / kPanel, y / kPanel, 32) + 7.0 * valueNoise(x, y, 4, kCeilN, kCeilN, 33) +
            9.0 * grain(x, y, 34);
        if (hash01(x, y, 35) < 0.04) v -= 55.0;  // speckle
      }
      t[static_cast<std::size_t>(y) * kCeilN + static_cast<std::size_t>(x)] = static_cast<float>(v);
    }
  }
  return {kCeilN, kCeilN, kCeilTexel, std::move(t)};
}

}  // namespace

Texture::Texture(int width, int height, double texel_m, std::vector<float> base) {
  auto pow2 = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  if (!pow2(width) || !pow2(height) || base.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) ||
      !(texel_m > 0.0)) {
    throw std::invalid_argument("Texture: sizes must be powers of two matching the texel count, texel size > 0");
  }
  Level l0;
  l0.width = width;
  l0.height = height;
  l0.texel_m = texel_m;
  l0.inv_texel = 1.0 / texel_m;
  l0.texels = std::move(base);
  for (auto& v : l0.texels) v = std::clamp(v, 0.0F, 255.0F);
  levels_.push_back(std::move(l0));
  while (levels_.back().width >= 2 && levels_.back().height >= 2) {
    const Level& src = levels_.back();
    Level dst;
    dst.width = src.width / 2;
    dst.height = src.height / 2;
    dst.texel_m = src.texel_m * 2.0;
    dst.inv_texel = 1.0 / dst.texel_m;
    dst.texels.resize(static_cast<std::size_t>(dst.width) * static_cast<std::size_t>(dst.height));
    for (int y = 0; y < dst.height; ++y) {
      const float* r0 = &src.texels[static_cast<std::size_t>(2 * y) * static_cast<std::size_t>(src.width)];
      const float* r1 = r0 + src.width;
      for (int x = 0; x < dst.width; ++x) {
        dst.texels[static_cast<std::size_t>(y) * static_cast<std::size_t>(dst.width) + static_cast<std::size_t>(x)] =
            0.25F * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
      }
    }
    levels_.push_back(std::move(dst));
  }
}

int Texture::levelFor(double footprint_m) const noexcept {
  const double ratio = footprint_m * levels_[0].inv_texel;
  if (!(ratio > 1.0)) return 0;  // also NaN
  const int l = static_cast<int>(std::lround(std::log2(ratio)));
  return std::min(l, levels() - 1);
}

float Texture::mean() const noexcept {
  double sum = 0.0;
  for (const float v : levels_[0].texels) sum += v;
  return static_cast<float>(sum / static_cast<double>(levels_[0].texels.size()));
}

SurfaceTextures SurfaceTextures::make() { return {makeWall(), makeFloor(), makeCeiling()}; }

}  // namespace aerobat::sim
