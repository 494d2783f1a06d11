#include "aerobat/model/camera_geometry.hpp"

namespace aerobat::model {

CameraGeometry CameraGeometry::fromConfig(const core::ConfigNode& cfg) {
  CameraGeometry g;
  g.width = static_cast<int>(cfg.getInt("width", g.width, 16, 4096));
  g.height = static_cast<int>(cfg.getInt("height", g.height, 16, 4096));
  g.hfov_rad = cfg.getNumber("hfov_rad", g.hfov_rad, 0.1, 3.0);
  g.baseline_m = cfg.getNumber("baseline_m", g.baseline_m, 0.01, 2.0);
  return g;
}

}  // namespace aerobat::model
