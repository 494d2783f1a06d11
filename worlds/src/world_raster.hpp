#pragma once
// The layout rasterised into an occupancy grid, and the route's clearance on it (private to
// world_generator.cpp).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aerobat/worlds/world_generator.hpp"


namespace aerobat::worlds {

struct RasterResult {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> occupied;  ///< row-major, row 0 at y = 0
  Eigen::Vector2d shift_W = Eigen::Vector2d::Zero();  ///< added to layout coordinates: grid origin at (0, 0)
  double min_clearance_m = 0.0;  ///< along the path, a lower bound from the distance transform
};

/// Carve the free shapes out of rock, put the pillars back, and measure the path's clearance
/// with cv::distanceTransform (exact Euclidean, DIST_MASK_PRECISE).
[[nodiscard]] RasterResult rasterise(const std::vector<LayoutShape>& shapes, const std::vector<PathPiece>& path,
                                     const GeneratorOptions& o);

}  // namespace aerobat::worlds
