#pragma once
/// \file feature_triangulator.hpp
/// Least-squares triangulation of one feature from its stereo observations over the clone
/// window (Mourikis & Roumeliotis 2007, Sun et al. 2018): Gauss-Newton with Levenberg-Marquardt
/// damping on the anchored inverse depth (alpha, beta, rho) in the left camera of the newest
/// observation, residuals in both cameras of every observation, started from the anchor's
/// stereo disparity. A plain 3-parameter problem: a hand-written solver is cheaper than Ceres.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "aerobat/estimation/feature_database.hpp"
#include "aerobat/estimation/stereo_camera_model.hpp"

namespace aerobat::estimation {

struct TriangulationOptions {
  double min_depth_m = 0.15;
  double max_depth_m = 60.0;
  double max_rms_px = 3.0;
  int max_iterations = 10;
};

struct Triangulation {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double rms_px = 0.0;  ///< reprojection rms over all coordinates
};

/// Triangulate from observations[i] seen from left camera poses cams[i] (same order, >= 1).
/// Nothing when the solution is behind a camera, out of the depth range or fits badly.
[[nodiscard]] std::optional<Triangulation> triangulate(const std::vector<FeatureObservation>& observations,
                                                       const std::vector<CameraPoseW>& cams,
                                                       const StereoCameraModel& model,
                                                       const TriangulationOptions& options);

}  // namespace aerobat::estimation
