// World ray casts: exact grid DDA (Amanatides & Woo, 1987) against cell faces, plus the
// floor and ceiling planes for 3D rays.
#include <cmath>

#include "aerobat/sim/world.hpp"

namespace aerobat::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Along-wall coordinate for a face with unit normal n (axis-aligned): increases to the right
/// of a viewer looking at the face (looking along -n).
double wallU(const Eigen::Vector2d& p, const Eigen::Vector2d& n) noexcept {
  // Right of the view direction -n is (-n.y, n.x) rotated: right(f) = (f.y, -f.x) with f = -n.
  return -n.y() * p.x() + n.x() * p.y();
}

std::int64_t faceKey(int axis, int line, int normal_sign) noexcept {
  return (static_cast<std::int64_t>(line) * 2 + axis) * 2 + (normal_sign > 0 ? 1 : 0);
}

}  // namespace

RayHit2D World::raycast2D(const Eigen::Vector2d& origin_W, double angle, double max_range) const noexcept {
  return raycast2D(origin_W, Eigen::Vector2d(std::cos(angle), std::sin(angle)), max_range);
}

RayHit2D World::raycast2D(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_range) const noexcept {
  RayHit2D r;
  r.distance = max_range;
  int ix = cellX(o.x());
  int iy = cellY(o.y());
  if (cellOccupied(ix, iy)) {
    r.hit = true;
    r.distance = 0.0;
    r.point_W = o;
    r.normal_W = -d;
    r.cell_x = ix;
    r.cell_y = iy;
    return r;
  }
  if (d.x() == 0.0 && d.y() == 0.0) return r;
  const int sx = d.x() > 0.0 ? 1 : -1;
  const int sy = d.y() > 0.0 ? 1 : -1;
  const double x0 = origin_W_.x();
  const double y0 = origin_W_.y();
  // Parameter of the next x / y cell face, computed from the face position each time (not
  // accumulated), so the hit distance carries only one rounding.
  auto nextTx = [&] { return d.x() == 0.0 ? kInf : (x0 + (ix + (sx > 0 ? 1 : 0)) * res_ - o.x()) / d.x(); };
  auto nextTy = [&] { return d.y() == 0.0 ? kInf : (y0 + (iy + (sy > 0 ? 1 : 0)) * res_ - o.y()) / d.y(); };
  double tx = nextTx();
  double ty = nextTy();
  for (;;) {
    const bool step_x = tx <= ty;
    const double t = step_x ? tx : ty;
    if (!(t <= max_range)) return r;
    if (step_x) {
      ix += sx;
    } else {
      iy += sy;
    }
    if (cellOccupied(ix, iy)) {
      r.hit = true;
      r.distance = t;
      r.cell_x = ix;
      r.cell_y = iy;
      if (step_x) {
        const int line = ix + (sx > 0 ? 0 : 1);
        r.point_W = {x0 + line * res_, o.y() + t * d.y()};
        r.normal_W = {-static_cast<double>(sx), 0.0};
        r.face_key = faceKey(0, line, -sx);
      } else {
        const int line = iy + (sy > 0 ? 0 : 1);
        r.point_W = {o.x() + t * d.x(), y0 + line * res_};
        r.normal_W = {0.0, -static_cast<double>(sy)};
        r.face_key = faceKey(1, line, -sy);
      }
      r.wall_u = wallU(r.point_W, r.normal_W);
      return r;
    }
    if (step_x) {
      tx = nextTx();
    } else {
      ty = nextTy();
    }
  }
}

RayHit3D World::raycast3D(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double max_range) const noexcept {
  RayHit3D r;
  r.distance = max_range;
  const double norm = dir.norm();
  if (!(norm > 0.0)) return r;
  const Eigen::Vector3d d = dir / norm;
  // A ray starting inside something hits it at once.
  if (o.z() <= 0.0 || o.z() >= wall_height_ || occupied(o.x(), o.y())) {
    r.distance = 0.0;
    r.point_W = o;
    r.normal_W = -d;
    r.surface = o.z() <= 0.0 ? Surface::kFloor : (o.z() >= wall_height_ ? Surface::kCeiling : Surface::kWall);
    return r;
  }
  double t_plane = kInf;
  Surface plane = Surface::kNone;
  if (d.z() < 0.0) {
    t_plane = -o.z() / d.z();
    plane = Surface::kFloor;
  } else if (d.z() > 0.0) {
    t_plane = (wall_height_ - o.z()) / d.z();
    plane = Surface::kCeiling;
  }
  const double t_limit = std::min(t_plane, max_range);
  const double horiz = std::hypot(d.x(), d.y());
  if (horiz > 0.0) {
    const Eigen::Vector2d d2(d.x() / horiz, d.y() / horiz);
    const RayHit2D h = raycast2D(o.head<2>(), d2, t_limit * horiz);
    if (h.hit) {
      const double t = h.distance / horiz;
      r.surface = Surface::kWall;
      r.distance = t;
      r.point_W = {h.point_W.x(), h.point_W.y(), o.z() + t * d.z()};
      r.normal_W = {h.normal_W.x(), h.normal_W.y(), 0.0};
      r.wall_u = h.wall_u;
      r.face_key = h.face_key;
      return r;
    }
  }
  if (t_plane <= max_range) {
    r.surface = plane;
    r.distance = t_plane;
    r.point_W = o + t_plane * d;
    r.point_W.z() = plane == Surface::kFloor ? 0.0 : wall_height_;
    r.normal_W = {0.0, 0.0, plane == Surface::kFloor ? 1.0 : -1.0};
  }
  return r;
}

}  // namespace aerobat::sim
