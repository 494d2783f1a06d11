#include "aerobat/sim/surface_patch_mask.hpp"

#include <cmath>

namespace aerobat::sim {
namespace {

/// splitmix64's finaliser: a bijective 64-bit mix.
std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Grid cell index of coordinate `m` (far outside any world, or NaN: cell 0).
std::int64_t cellIndex(double m, double inv_size) noexcept {
  const double c = std::floor(m * inv_size);
  return std::abs(c) < 1e15 ? static_cast<std::int64_t>(c) : 0;
}

}  // namespace

SurfacePatchMask::SurfacePatchMask(const WallTextureOptions& options)
    : active_(!options.full()),
      fraction_(options.patch_fraction),
      inv_size_(1.0 / options.patch_size_m),
      seed_(options.seed) {
  for (const auto& p : options.patches) {
    patch_centres_W_.push_back(p.center_W);
    patch_half_m_.push_back(0.5 * p.size_m);
  }
}

bool SurfacePatchMask::inPatch(const Eigen::Vector3d& p_W) const noexcept {
  for (std::size_t i = 0; i < patch_centres_W_.size(); ++i) {
    if ((p_W - patch_centres_W_[i]).cwiseAbs().maxCoeff() <= patch_half_m_[i]) return true;
  }
  return false;
}

bool SurfacePatchMask::randomCell(std::uint64_t surface, double a, double b) const noexcept {
  if (!(fraction_ > 0.0)) return false;
  std::uint64_t h = mix(surface ^ mix(seed_));
  h = mix(h ^ static_cast<std::uint64_t>(cellIndex(a, inv_size_)));
  h = mix(h ^ static_cast<std::uint64_t>(cellIndex(b, inv_size_)));
  return static_cast<double>(h >> 11) * 0x1.0p-53 < fraction_;
}

}  // namespace aerobat::sim
