#pragma once
/// \file feature_window.hpp
/// What the estimator sees, for the perception-aware planner (thesis §5.1, eq. 5.2) and the
/// run's perception figures:
/// - triangulateStereo(): a stereo feature's position in W from its disparity and the left
///   camera pose of the estimate at the frame time (depth z = f_x b / (u_l − u_r));
/// - frameVisibility(): Σσ over a frame's tracked features with θ read from their pixels,
///   θ = atan(‖(u − c_x, v − c_y)‖ / f) (f = f_x; square pixels), the σ of eq. 5.1;
/// - FeatureWindow: the features observed within the last `window_s`, one position per
///   feature id (its newest), newest first — the l_i of eq. 5.2.
///
/// Thread safety: plain values and functions; a FeatureWindow belongs to one thread.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/time.hpp"
#include "aerobat/estimation/feature_frame.hpp"
#include "aerobat/model/camera_rig.hpp"

namespace aerobat::estimation {

/// Disparities below this (px) are too far to place (and noise can make them negative).
inline constexpr double kMinTriangulationDisparityPx = 0.5;

/// p_W of a stereo feature seen from the left camera pose `cam`; false when its disparity is
/// below kMinTriangulationDisparityPx or the intrinsics are invalid.
[[nodiscard]] bool triangulateStereo(const StereoIntrinsics& k, const StereoFeature& f, const model::CameraPose& cam,
                                     Eigen::Vector3d& p_W) noexcept;

/// σ of eq. 5.1 at angle θ (0 outside [0, θ_max)).
[[nodiscard]] double visibilityOfAngle(double theta_rad, double theta_max_rad) noexcept;

/// Σσ over the frame's features, θ from their left pixels (file comment). 0 without valid
/// intrinsics.
[[nodiscard]] double frameVisibility(const FeatureFrame& frame, double theta_max_rad) noexcept;

/// The features of the last window_s, newest observation of each id.
class FeatureWindow {
 public:
  explicit FeatureWindow(double window_s = 0.2) noexcept : window_ns_(core::secondsToNs(window_s)) {}

  /// Add a frame's features, triangulated from `cam` (the estimate's left camera at the
  /// frame time); features that cannot be placed are skipped. Frames in time order.
  void add(const FeatureFrame& frame, const model::CameraPose& cam);

  /// Positions observed within window_s before t_ns (inclusive), newest first (ties: the
  /// frame's order), at most `max_count`. Older entries are dropped for good.
  [[nodiscard]] std::vector<Eigen::Vector3d> recent(core::TimeNs t_ns, std::size_t max_count);

  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }

 private:
  struct Entry {
    std::int64_t id = -1;
    core::TimeNs t_ns = 0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  };
  core::TimeNs window_ns_;
  std::vector<Entry> entries_;  ///< oldest first; one per id
};

}  // namespace aerobat::estimation
