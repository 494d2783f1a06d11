#pragma once
/// \file test_worlds.hpp
/// Shared fixtures of the sim sensor/world tests: a small box world with a pillar whose
/// geometry is known in closed form, analytic ray/box helpers, temp directories and the path
/// of the shipped worlds.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <unistd.h>

#include "aerobat/sim/world.hpp"

namespace aerobat::sim::testing {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Axis-aligned rectangle [lo, hi].
struct Rect {
  Eigen::Vector2d lo;
  Eigen::Vector2d hi;
  [[nodiscard]] bool contains(const Eigen::Vector2d& p) const {
    return p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y();
  }
};

/// Euclidean distance from p to the rectangle (0 inside).
inline double boxDistance(const Eigen::Vector2d& p, const Rect& r) {
  const double dx = std::max({r.lo.x() - p.x(), 0.0, p.x() - r.hi.x()});
  const double dy = std::max({r.lo.y() - p.y(), 0.0, p.y() - r.hi.y()});
  return std::hypot(dx, dy);
}

/// Distance from an inside point to the rectangle's boundary.
inline double insideDistance(const Eigen::Vector2d& p, const Rect& r) {
  return std::min({p.x() - r.lo.x(), r.hi.x() - p.x(), p.y() - r.lo.y(), r.hi.y() - p.y()});
}

/// Ray parameter where a ray from inside r leaves it (d unit).
inline double rayExit(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Rect& r) {
  double t = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] > 0) t = std::min(t, (r.hi[k] - o[k]) / d[k]);
    if (d[k] < 0) t = std::min(t, (r.lo[k] - o[k]) / d[k]);
  }
  return t;
}

/// Ray parameter where a ray from outside r enters it, or inf (slab method).
inline double rayEntry(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Rect& r) {
  double t0 = 0.0, t1 = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < r.lo[k] || o[k] > r.hi[k]) return kInf;
      continue;
    }
    double a = (r.lo[k] - o[k]) / d[k];
    double b = (r.hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 ? t0 : kInf;
}

/// 60 x 40 cells of 0.1 m at origin (-1, -2): a one-cell border wall around the free
/// interior and a 0.5 x 0.5 m pillar. Wall height 3 m.
struct BoxWorld {
  static constexpr int kWidth = 60;
  static constexpr int kHeight = 40;
  static constexpr double kRes = 0.1;
  static constexpr double kWallHeight = 3.0;
  Eigen::Vector2d origin{-1.0, -2.0};
  Rect interior;  ///< free space (minus the pillar)
  Rect pillar;    ///< occupied cells ix 20..24, iy 15..19

  BoxWorld() {
    interior = {cornerOf(1, 1), cornerOf(kWidth - 1, kHeight - 1)};
    pillar = {cornerOf(20, 15), cornerOf(25, 20)};
  }
  [[nodiscard]] Eigen::Vector2d cornerOf(int ix, int iy) const { return origin + kRes * Eigen::Vector2d(static_cast<double>(ix), static_cast<double>(iy)); }

  /// Occupancy, row 0 at the bottom (world convention).
  [[nodiscard]] std::vector<std::uint8_t> occupancy() const {
    std::vector<std::uint8_t> occ(kWidth * kHeight, 0);
    for (int iy = 0; iy < kHeight; ++iy) {
      for (int ix = 0; ix < kWidth; ++ix) {
        const bool border = ix == 0 || iy == 0 || ix == kWidth - 1 || iy == kHeight - 1;
        const bool in_pillar = ix >= 20 && ix < 25 && iy >= 15 && iy < 20;
        occ[iy * kWidth + ix] = border || in_pillar ? 1 : 0;
      }
    }
    return occ;
  }
  /// PGM picture of the same map (row 0 at the top, 254 free, 0 occupied).
  [[nodiscard]] std::vector<std::uint8_t> picture() const {
    const auto occ = occupancy();
    std::vector<std::uint8_t> img(occ.size());
    for (int row = 0; row < kHeight; ++row) {
      for (int ix = 0; ix < kWidth; ++ix) img[row * kWidth + ix] = occ[(kHeight - 1 - row) * kWidth + ix] ? 0 : 254;
    }
    return img;
  }
  [[nodiscard]] World world(std::vector<Eigen::Vector3d> landmarks = {}) const {
    return World::fromOccupancy(kWidth, kHeight, kRes, origin, occupancy(), kWallHeight, std::move(landmarks), "box");
  }
  [[nodiscard]] bool isFree(const Eigen::Vector2d& p) const { return interior.contains(p) && !pillarContains(p); }
  [[nodiscard]] bool pillarContains(const Eigen::Vector2d& p) const {
    return p.x() >= pillar.lo.x() && p.x() <= pillar.hi.x() && p.y() >= pillar.lo.y() && p.y() <= pillar.hi.y();
  }
  /// Analytic distance along a horizontal ray from a free point to the first wall.
  [[nodiscard]] double rayDistance(const Eigen::Vector2d& o, const Eigen::Vector2d& d) const {
    return std::min(rayExit(o, d, interior), rayEntry(o, d, pillar));
  }
  /// Analytic signed distance (positive in free space).
  [[nodiscard]] double signedDistance(const Eigen::Vector2d& p) const {
    if (isFree(p)) {
      return std::min(insideDistance(p, interior), boxDistance(p, pillar));
    }
    if (pillarContains(p)) return -insideDistance(p, pillar);
    return -boxDistance(p, interior);  // border wall or outside the grid
  }
};

/// A fresh directory under the system temp dir, removed with its contents on destruction.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("aerobat_sim_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// Write a text or binary file inside the directory; returns its path.
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::ofstream f(p, std::ios::binary);
    f << content;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// Root of the source tree (AEROBAT_SOURCE_DIR, set by the test runner).
inline std::filesystem::path sourceDir() {
  const char* dir = std::getenv("AEROBAT_SOURCE_DIR");
  return dir != nullptr ? std::filesystem::path(dir) : std::filesystem::path(".");
}

inline std::filesystem::path shippedWorld(const std::string& name) {
  return sourceDir() / "config" / "worlds" / (name + ".yaml");
}

/// The shipped worlds with their suggested start (x, y, z, yaw) and goal (x, y, z).
struct ShippedWorld {
  std::string name;
  Eigen::Vector4d start;
  Eigen::Vector3d goal;
  double corridor_width;
};
inline std::vector<ShippedWorld> shippedWorlds() {
  return {{"hallway", {8.0, 9.6, 1.5, 0.0}, {47.0, 28.4, 1.5}, 3.2},
          {"straight_features", {4.0, 2.6, 1.5, 0.0}, {36.0, 2.6, 1.5}, 3.2},
          {"zigzag", {5.0, 3.5, 1.5, 0.0}, {33.5, 27.0, 1.5}, 3.0},
          {"u_turn", {6.0, 10.75, 1.5, 0.0}, {8.0, 3.75, 1.5}, 3.5},
          {"s_bend", {5.0, 17.65, 1.5, 0.0}, {33.0, 4.65, 1.5}, 3.3}};
}

}  // namespace aerobat::sim::testing
