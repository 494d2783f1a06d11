#include "aerobat/worlds/layout_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerobat::worlds {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

bool segmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

}  // namespace

OrientedRect OrientedRect::between(const Eigen::Vector2d& a_W, const Eigen::Vector2d& b_W, double width_m,
                                   double back_m, double ahead_m) {
  const Eigen::Vector2d d = b_W - a_W;
  const double len = d.norm();
  OrientedRect r;
  r.axis_W = len > 1e-12 ? Eigen::Vector2d(d / len) : Eigen::Vector2d::UnitX();
  const Eigen::Vector2d lo = a_W - back_m * r.axis_W;
  const Eigen::Vector2d hi = b_W + ahead_m * r.axis_W;
  r.center_W = 0.5 * (lo + hi);
  r.half_length_m = 0.5 * (len + back_m + ahead_m);
  r.half_width_m = 0.5 * width_m;
  return r;
}

bool OrientedRect::contains(const Eigen::Vector2d& p_W) const noexcept {
  const Eigen::Vector2d q = p_W - center_W;
  const Eigen::Vector2d normal(-axis_W.y(), axis_W.x());
  return std::abs(q.dot(axis_W)) <= half_length_m && std::abs(q.dot(normal)) <= half_width_m;
}

std::vector<Eigen::Vector2d> OrientedRect::corners() const {
  const Eigen::Vector2d l = half_length_m * axis_W;
  const Eigen::Vector2d w = half_width_m * Eigen::Vector2d(-axis_W.y(), axis_W.x());
  return {center_W - l - w, center_W + l - w, center_W + l + w, center_W - l + w};
}

double rectDistance(const OrientedRect& a, const OrientedRect& b) {
  const auto ca = a.corners();
  const auto cb = b.corners();
  for (const auto& p : ca) {
    if (b.contains(p)) return 0.0;
  }
  for (const auto& p : cb) {
    if (a.contains(p)) return 0.0;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    const auto& a0 = ca[i];
    const auto& a1 = ca[(i + 1) % 4];
    for (int j = 0; j < 4; ++j) {
      const auto& b0 = cb[j];
      const auto& b1 = cb[(j + 1) % 4];
      if (segmentsCross(a0, a1, b0, b1)) return 0.0;
      best = std::min({best, pointSegmentDistance(a0, b0, b1), pointSegmentDistance(a1, b0, b1),
                       pointSegmentDistance(b0, a0, a1), pointSegmentDistance(b1, a0, a1)});
    }
  }
  return best;
}

double PathPiece::length() const noexcept { return arc ? radius_m * std::abs(sweep_rad) : (b_W - a_W).norm(); }

Eigen::Vector2d PathPiece::at(double s) const noexcept {
  const double len = length();
  if (!arc) return len > 0.0 ? Eigen::Vector2d(a_W + (b_W - a_W) * (s / len)) : a_W;
  const double ang = start_angle_rad + (sweep_rad > 0 ? 1.0 : -1.0) * s / radius_m;
  return center_W + radius_m * Eigen::Vector2d(std::cos(ang), std::sin(ang));
}

std::vector<PathSample> samplePath(const std::vector<PathPiece>& pieces, double step_m) {
  std::vector<PathSample> out;
  double s0 = 0.0;
  for (const auto& piece : pieces) {
    const double len = piece.length();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
    for (int k = out.empty() ? 0 : 1; k <= n; ++k) {
      const double s = len * k / n;
      out.push_back({s0 + s, piece.at(s), piece.curvature()});
    }
    s0 += len;
  }
  return out;
}

}  // namespace aerobat::worlds
