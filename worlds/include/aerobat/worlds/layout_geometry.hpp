#pragma once
/// \file layout_geometry.hpp
/// Plane geometry of a generated world's layout: oriented rectangles (corridor segments, rooms,
/// branches, pillars), their distances, and the route's centre line as lines and circular arcs.

#include <vector>

#include <Eigen/Core>

namespace aerobat::worlds {

/// A rectangle of length 2·half_length along `axis_W` (unit) and width 2·half_width.
struct OrientedRect {
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis_W = Eigen::Vector2d::UnitX();
  double half_length_m = 0.0;
  double half_width_m = 0.0;

  /// The rectangle from `a_W` to `b_W` (width `width_m`), lengthened by `back_m` behind a and
  /// `ahead_m` past b.
  [[nodiscard]] static OrientedRect between(const Eigen::Vector2d& a_W, const Eigen::Vector2d& b_W, double width_m,
                                            double back_m, double ahead_m);
  [[nodiscard]] bool contains(const Eigen::Vector2d& p_W) const noexcept;
  /// Corners, counter-clockwise.
  [[nodiscard]] std::vector<Eigen::Vector2d> corners() const;
};

/// Distance between two rectangles, m (0 when they touch or overlap).
[[nodiscard]] double rectDistance(const OrientedRect& a, const OrientedRect& b);

/// One piece of the route's centre line: a straight line or a circular arc.
struct PathPiece {
  bool arc = false;
  Eigen::Vector2d a_W = Eigen::Vector2d::Zero();  ///< line: start; arc: start point
  Eigen::Vector2d b_W = Eigen::Vector2d::Zero();  ///< line: end
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();  ///< arc only
  double radius_m = 0.0;                              ///< arc only
  double start_angle_rad = 0.0;                       ///< arc: angle of a_W seen from the centre
  double sweep_rad = 0.0;                             ///< arc: signed (CCW > 0)

  [[nodiscard]] double length() const noexcept;
  /// The point at arc length s in [0, length()].
  [[nodiscard]] Eigen::Vector2d at(double s) const noexcept;
  /// Signed curvature (1/m, left turns > 0).
  [[nodiscard]] double curvature() const noexcept { return arc ? (sweep_rad > 0 ? 1.0 : -1.0) / radius_m : 0.0; }
};

/// A point of the sampled centre line.
struct PathSample {
  double s_m = 0.0;
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
  double curvature_per_m = 0.0;
};

/// The pieces sampled every `step_m` (and at every piece's end).
[[nodiscard]] std::vector<PathSample> samplePath(const std::vector<PathPiece>& pieces, double step_m);

}  // namespace aerobat::worlds
