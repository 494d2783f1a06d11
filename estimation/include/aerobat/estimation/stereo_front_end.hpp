#pragma once
/// \file stereo_front_end.hpp
/// Image front end of S-UKF-LG on rectified stereo pairs (after Sun et al. 2018, S-MSCKF):
///   - FAST corners on a grid_rows x grid_cols grid, at most max_features / cells per cell,
///     away from the tracked ones;
///   - KLT (pyramidal Lucas-Kanade) from the previous left image to the current one, with a
///     forward-backward consistency check;
///   - outlier rejection by RANSAC on the fundamental matrix between consecutive left images;
///   - left -> right KLT on the same row (rectified pair): tracked features start from their
///     previous disparity, new ones from zero disparity; |v_l - v_r| below stereo_max_dv_px and
///     disparity inside [min, max]; right -> left back-check;
///   - persistent ids and track lengths. A feature that loses its stereo match ends its track.
/// OpenCV stays inside the .cpp (pimpl).
///
/// Thread safety: not thread-safe; one instance per estimator, called from its thread.

#include <cstdint>
#include <memory>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/estimation/estimator_options.hpp"
#include "aerobat/estimation/feature_frame.hpp"

namespace aerobat::estimation {

/// Counters of the last processed frame.
struct FrontEndStats {
  int tracked = 0;          ///< features carried over from the previous frame
  int lost_klt = 0;         ///< temporal KLT failed or left the image
  int lost_backward = 0;    ///< forward-backward check failed
  int lost_ransac = 0;      ///< RANSAC outliers
  int lost_stereo = 0;      ///< stereo re-match of a tracked feature failed
  int detected = 0;         ///< new corners with a stereo match
  int detect_rejected = 0;  ///< new corners without a valid stereo match
  int features = 0;         ///< features in the output
};

class StereoFrontEnd {
 public:
  explicit StereoFrontEnd(const FrontEndOptions& options);
  ~StereoFrontEnd();
  StereoFrontEnd(const StereoFrontEnd&) = delete;
  StereoFrontEnd& operator=(const StereoFrontEnd&) = delete;
  StereoFrontEnd(StereoFrontEnd&&) noexcept;
  StereoFrontEnd& operator=(StereoFrontEnd&&) noexcept;

  /// Track into `frame` and write its stereo features (header and intrinsics from the frame)
  /// to `out` (its vector is reused).
  void process(const core::StereoFrame& frame, FeatureFrame& out);
  /// Convenience: a new FeatureFrame.
  [[nodiscard]] FeatureFrame process(const core::StereoFrame& frame);
  /// Forget all tracks (the next frame starts afresh; ids keep increasing).
  void reset();

  [[nodiscard]] const FrontEndStats& lastStats() const noexcept;
  [[nodiscard]] const FrontEndOptions& options() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerobat::estimation
