#pragma once
/// \file camera_geometry.hpp
/// Geometry of the stereo camera (thesis §5.2.2: 320x240, hfov 1.5 rad, no distortion): what
/// every module that projects into the images shares. Its rate and noise are the simulated
/// sensor's (sim::CameraOptions, which holds one of these), read from the same YAML group.

#include <string>

#include "aerobat/core/config.hpp"

namespace aerobat::model {

/// Image size, field of view and baseline of the rectified pinhole pair.
struct CameraGeometry {
  int width = 320;          ///< pixels
  int height = 240;         ///< pixels
  double hfov_rad = 1.5;    ///< horizontal field of view
  double baseline_m = 0.12;  ///< left to right camera, along the camera x axis

  /// Keys: width, height, hfov_rad, baseline_m (the camera group's other keys are left to
  /// their readers).
  static CameraGeometry fromConfig(const core::ConfigNode& cfg);
};

}  // namespace aerobat::model
