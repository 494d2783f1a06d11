#include "aerobat/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace aerobat::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

World World::fromOccupancy(int width, int height, double resolution, const Eigen::Vector2d& origin_W,
                           std::vector<std::uint8_t> occupied, double wall_height,
                           std::vector<Eigen::Vector3d> landmarks_W, std::string source) {
  if (width < 1 || height < 1) {
    throw core::ConfigError(source + ": grid size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is empty");
  }
  if (occupied.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw core::ConfigError(source + ": occupancy has " + std::to_string(occupied.size()) + " cells, expected " +
                            std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw core::ConfigError(source + ": resolution must be a positive number of metres per cell");
  }
  if (!(wall_height > 0.0) || !std::isfinite(wall_height)) {
    throw core::ConfigError(source + ": wall_height must be a positive number of metres");
  }
  if (!origin_W.allFinite()) throw core::ConfigError(source + ": origin must be finite");
  World w;
  w.width_ = width;
  w.height_ = height;
  w.res_ = resolution;
  w.origin_W_ = origin_W;
  w.wall_height_ = wall_height;
  w.occ_ = std::move(occupied);
  for (auto& c : w.occ_) c = c != 0 ? 1 : 0;
  if (std::find(w.occ_.begin(), w.occ_.end(), std::uint8_t{0}) == w.occ_.end()) {
    throw core::ConfigError(source + ": the map has no free cell");
  }
  w.landmarks_W_ = std::move(landmarks_W);
  w.source_ = std::move(source);
  w.buildDistanceTables();
  return w;
}

void World::buildDistanceTables() {
  const std::size_t n = occ_.size();
  occ_left_.assign(n, -1);
  free_left_.assign(n, -1);
  occ_right_.assign(n, width_);
  free_right_.assign(n, width_);
  for (int iy = 0; iy < height_; ++iy) {
    std::int32_t last_occ = -1, last_free = -1;
    for (int ix = 0; ix < width_; ++ix) {
      const std::size_t k = index(ix, iy);
      (occ_[k] != 0 ? last_occ : last_free) = ix;
      occ_left_[k] = last_occ;
      free_left_[k] = last_free;
    }
    last_occ = width_;
    last_free = width_;
    for (int ix = width_ - 1; ix >= 0; --ix) {
      const std::size_t k = index(ix, iy);
      (occ_[k] != 0 ? last_occ : last_free) = ix;
      occ_right_[k] = last_occ;
      free_right_[k] = last_free;
    }
  }
}

int World::cellX(double x) const noexcept {
  const double c = std::floor((x - origin_W_.x()) / res_);
  if (!(c >= -1.0)) return -1;  // also NaN: outside is occupied
  return c > width_ ? width_ : static_cast<int>(c);
}

int World::cellY(double y) const noexcept {
  const double c = std::floor((y - origin_W_.y()) / res_);
  if (!(c >= -1.0)) return -1;
  return c > height_ ? height_ : static_cast<int>(c);
}

bool World::occupied(const Eigen::Vector3d& p_W) const noexcept {
  return !(p_W.z() > 0.0 && p_W.z() < wall_height_) || occupied(p_W.x(), p_W.y());
}

double World::rowDistanceX(double x, int ix, int row, bool target) const noexcept {
  // Horizontal gap from x to the nearest cell of `target` occupancy in `row`; inf if none.
  const double x0 = origin_W_.x();
  int left = -1;
  int right = width_;
  if (target) {  // ix is inside the grid (the query point is free)
    left = occ_left_[index(ix, row)];
    right = occ_right_[index(ix, row)];
    // Columns -1 and width_ are the occupied outside.
  } else {
    if (ix < 0) {
      right = free_right_[index(0, row)];
    } else if (ix >= width_) {
      left = free_left_[index(width_ - 1, row)];
    } else {
      left = free_left_[index(ix, row)];
      right = free_right_[index(ix, row)];
    }
    if (left < 0 && right >= width_) return kInf;
  }
  double dx = kInf;
  if (target || left >= 0) dx = std::min(dx, x - (x0 + (left + 1) * res_));
  if (target || right < width_) dx = std::min(dx, (x0 + right * res_) - x);
  return std::max(dx, 0.0);
}

double World::distanceToNearest(double x, double y, int ix, int iy, bool target) const noexcept {
  const double y0 = origin_W_.y();
  auto dyOfRow = [&](int row) {
    const double lo = y0 + row * res_;
    return std::max({0.0, lo - y, y - (lo + res_)});
  };
  double best = kInf;
  const int start = std::clamp(iy, 0, height_ - 1);
  // Walk rows away from the query in both directions; stop once the row gap alone is no
  // better than the best candidate (the gap only grows further out).
  for (int dir : {+1, -1}) {
    for (int row = dir > 0 ? start : start - 1;; row += dir) {
      const bool outside = row < 0 || row >= height_;
      const double dy = outside ? (dir > 0 ? y0 + row * res_ - y : y - (y0 + (row + 1) * res_)) : dyOfRow(row);
      if (std::max(dy, 0.0) >= best) break;
      if (outside) {
        if (target) best = std::max(dy, 0.0);  // the whole outside row is occupied
        break;
      }
      const double dx = rowDistanceX(x, ix, row, target);
      if (dx < kInf) best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

double World::signedDistance(double x, double y) const noexcept {
  const int ix = cellX(x);
  const int iy = cellY(y);
  if (!cellOccupied(ix, iy)) return distanceToNearest(x, y, ix, iy, true);
  return -distanceToNearest(x, y, ix, iy, false);
}

double World::signedDistance(const Eigen::Vector3d& p_W) const noexcept {
  const double d2 = signedDistance(p_W.x(), p_W.y());
  const double z = p_W.z();
  if (d2 > 0.0 && z > 0.0 && z < wall_height_) return std::min({d2, z, wall_height_ - z});
  // Inside: the free set is (free 2D region) x (0, h), so the distance to it combines the
  // horizontal and vertical gaps.
  const double gap_xy = std::max(0.0, -d2);
  const double gap_z = std::max({0.0, -z, z - wall_height_});
  return -std::hypot(gap_xy, gap_z);
}

bool World::collides(const Eigen::Vector3d& p_W, double radius) const noexcept {
  return !(signedDistance(p_W) >= radius);
}

double World::diagonal() const noexcept {
  return res_ * std::hypot(static_cast<double>(width_), static_cast<double>(height_));
}

std::string World::describe() const {
  const auto free_cells = std::count(occ_.begin(), occ_.end(), std::uint8_t{0});
  std::ostringstream os;
  os << "world " << source_ << ": " << width_ << "x" << height_ << " cells at " << res_ << " m ("
     << width_ * res_ << " x " << height_ * res_ << " m), origin (" << origin_W_.x() << ", " << origin_W_.y()
     << "), wall height " << wall_height_ << " m, " << free_cells << " free cells, " << landmarks_W_.size()
     << " landmarks";
  if (!wall_texture_.full()) os << ", " << wall_texture_.describe();
  return os.str();
}

World World::withWallTexture(WallTextureOptions texture) const {
  texture.validate();
  World w = *this;
  w.wall_texture_ = std::move(texture);
  return w;
}

}  // namespace aerobat::sim
