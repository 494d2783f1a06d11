#pragma once
/// \file feature_frame.hpp
/// Stereo feature observations at one instant: what a front end hands to the filter. Both the
/// image front end (stereo_front_end.hpp) and the simulator's landmark camera produce it; the
/// latter through toFeatureFrame(), a template so that estimation stays free of the sim
/// library (DESIGN.md §1: core <- sim, estimation).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"

namespace aerobat::estimation {

/// One feature seen by both rectified cameras. `id` stays the same while the feature is tracked.
struct StereoFeature {
  std::int64_t id = -1;
  Eigen::Vector2d uv_left = Eigen::Vector2d::Zero();   ///< px
  Eigen::Vector2d uv_right = Eigen::Vector2d::Zero();  ///< px
  std::int32_t track_length = 1;  ///< frames this feature has been tracked, this one included
};

/// Pinhole intrinsics of the rectified pair (square pixels, no distortion) and its baseline.
struct StereoIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< px
  double baseline_m = 0.0;                        ///< right camera along +x of the left one
  [[nodiscard]] bool valid() const noexcept { return fx > 0.0 && fy > 0.0 && baseline_m > 0.0; }
};

/// All stereo features of one frame.
struct FeatureFrame {
  core::MsgHeader header;  ///< t_sample_ns = exposure time of the pair
  StereoIntrinsics intrinsics;
  std::vector<StereoFeature> features;
};

/// A FeatureFrame from a sim::LandmarkFrame (or anything with the same fields: header, fx, fy,
/// cx, cy, baseline_m, count, observations[i].{id, uv_left, uv_right}). Landmark ids are the
/// feature ids, so a landmark keeps its track while it stays visible.
template <typename LandmarkFrameT>
[[nodiscard]] FeatureFrame toFeatureFrame(const LandmarkFrameT& lm) {
  FeatureFrame f;
  f.header = lm.header;
  f.intrinsics.fx = lm.fx;
  f.intrinsics.fy = lm.fy;
  f.intrinsics.cx = lm.cx;
  f.intrinsics.cy = lm.cy;
  f.intrinsics.baseline_m = lm.baseline_m;
  f.features.reserve(static_cast<std::size_t>(lm.count));
  for (int i = 0; i < lm.count; ++i) {
    const auto& o = lm.observations[static_cast<std::size_t>(i)];
    StereoFeature s;
    s.id = static_cast<std::int64_t>(o.id);
    s.uv_left = o.uv_left;
    s.uv_right = o.uv_right;
    f.features.push_back(s);
  }
  return f;
}

}  // namespace aerobat::estimation
