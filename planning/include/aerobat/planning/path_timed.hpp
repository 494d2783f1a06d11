#pragma once
/// \file path_timed.hpp
/// Time parametrisation of a smoothed path (thesis §4.2): the path is sampled by arc length,
/// curvature κ(s) is evaluated exactly on the Bézier derivatives, speed is
/// v(s) = max(v_min, v_max − m κ(s)) and time t(s) = ∫₀ˢ ds / v (trapezoidal rule on the
/// samples). Queries by time interpolate s between samples and evaluate the pieces exactly,
/// so positions lie on the smoothed curve.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/planning/path_smoothed.hpp"
#include "aerobat/planning/planning_options.hpp"

namespace aerobat::planning {

struct PathSample {
  double s_m = 0.0;    ///< arc length from the start
  double t_s = 0.0;    ///< time from the start
  int piece = -1;      ///< piece of the SmoothedPath (−1 for a point path)
  double u = 0.0;      ///< Bézier parameter within the piece
  double kappa = 0.0;  ///< curvature, 1/m
  double v_mps = 0.0;  ///< speed
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

/// A value type built once per planning cycle; const queries are safe from any thread.
class TimedPath {
 public:
  TimedPath() = default;
  /// Sample `path` every speed.sample_ds_m (each piece gets a whole number of equal arc-length
  /// steps no longer than that, and a sample at each piece boundary).
  TimedPath(SmoothedPath path, const SpeedOptions& speed);

  [[nodiscard]] bool empty() const noexcept { return samples_.empty(); }
  [[nodiscard]] double duration() const noexcept { return samples_.empty() ? 0.0 : samples_.back().t_s; }
  [[nodiscard]] double length() const noexcept { return samples_.empty() ? 0.0 : samples_.back().s_m; }

  /// Position at time t (clamped to [0, duration]).
  [[nodiscard]] Eigen::Vector3d positionAt(double t_s) const;
  /// Velocity at time t: unit tangent × v(s(t)); zero for a point path.
  [[nodiscard]] Eigen::Vector3d velocityAt(double t_s) const;
  [[nodiscard]] Eigen::Vector3d tangentAt(double t_s) const;
  [[nodiscard]] double sAt(double t_s) const;
  [[nodiscard]] double tAt(double s_m) const;
  [[nodiscard]] double speedAt(double t_s) const;
  [[nodiscard]] double curvatureAt(double t_s) const;
  /// v(κ) of the speed options.
  [[nodiscard]] double speedForCurvature(double kappa) const noexcept;

  /// Smallest signed clearance of the samples in `field` (the smoothed path cuts corners, so
  /// it can be below the RRT radius).
  [[nodiscard]] double minClearance(const mapping::DistanceField2D& field) const;

  [[nodiscard]] const std::vector<PathSample>& samples() const noexcept { return samples_; }
  [[nodiscard]] const SmoothedPath& path() const noexcept { return path_; }
  [[nodiscard]] const SpeedOptions& speedOptions() const noexcept { return speed_; }

 private:
  struct Locus {
    int piece = -1;
    double u = 0.0;
    double frac = 0.0;     // position between samples [i, i + 1]
    std::size_t i = 0;
  };
  [[nodiscard]] Locus locateTime(double t_s) const;
  [[nodiscard]] Locus locateArc(double s_m) const;
  [[nodiscard]] Locus between(std::size_t i, double frac) const;
  void samplePiece(int index, double s_base);

  SmoothedPath path_;
  SpeedOptions speed_;
  std::vector<PathSample> samples_;
};

/// A transcription's cold-start guide: intervals + 1 positions equally spaced in time over
/// `path` up to t_on_path_s, then on in a straight line from there to p_end_W over t_extra_s
/// (an off-path horizon point; 0 = none). Every position is finite: the knot times k T / N
/// can round past t_on_path_s, and with no off-path part such a knot stays on the path.
[[nodiscard]] std::vector<Eigen::Vector3d> guidePositions(const TimedPath& path, double t_on_path_s,
                                                          const Eigen::Vector3d& p_end_W, double t_extra_s,
                                                          int intervals);

}  // namespace aerobat::planning
