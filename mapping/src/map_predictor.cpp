#include "aerobat/mapping/map_predictor.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace aerobat::mapping {
namespace {

/// Moves an exact face hit into the wall cell (see OctomapMapper::insertLidarScan).
constexpr double kFaceNudgeM = 1e-3;

}  // namespace

MapPredictor::MapPredictor(TrueWorldView& world, const MapPredictorOptions& options)
    : world_(world), options_(options) {
  if (options_.sensor == PredictionSensor::kStereo) {
    if (options_.stereo_rays < 2) throw std::invalid_argument("MapPredictorOptions: stereo_rays must be >= 2");
    if (!(options_.stereo_max_depth_m > 0.0)) {
      throw std::invalid_argument("MapPredictorOptions: stereo_max_depth_m must be > 0");
    }
    if (!(options_.camera.hfov_rad > 0.0 && options_.camera.hfov_rad < 3.1)) {
      throw std::invalid_argument("MapPredictorOptions: camera.hfov_rad must be in (0, 3.1)");
    }
  }
}

std::vector<SensorPose> MapPredictor::samplePoses(const std::function<SensorPose(double)>& pose_at,
                                                  double prediction_s, double rate_hz) {
  std::vector<SensorPose> poses;
  if (!(rate_hz > 0.0) || !(prediction_s > 0.0)) return poses;
  const double dt = 1.0 / rate_hz;
  for (int k = 1; k * dt <= prediction_s + 1e-9; ++k) poses.push_back(pose_at(k * dt));
  return poses;
}

PredictionStats MapPredictor::predict(const OccupancyGrid2D& current, std::span<const SensorPose> poses,
                                      OccupancyGrid2D& predicted) {
  predicted = current;  // same size: the cell buffer is reused
  PredictionStats stats;
  if (predicted.empty()) return stats;
  for (const SensorPose& pose : poses) {
    ++stats.poses;
    const Eigen::Vector2d o = pose.p_W.head<2>();
    if (options_.sensor == PredictionSensor::kLidar) {
      world_.lidarScan(pose.p_W, pose.yaw, scan_);
      for (int k = 0; k < scan_.beam_count; ++k) {
        const double a = pose.yaw + scan_.angle_min + k * scan_.angle_increment;
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        const double r = scan_.ranges[static_cast<std::size_t>(k)];
        const bool hit = r < scan_.range_max;
        stats.cells_revealed += traceRay(o, o + (hit ? r + kFaceNudgeM : r) * dir, hit, predicted);
        ++stats.rays;
      }
    } else {
      const int n = options_.stereo_rays;
      const double fov = options_.camera.hfov_rad;
      for (int k = 0; k < n; ++k) {
        const double off = fov * (static_cast<double>(k) / (n - 1) - 0.5);
        const double range = options_.stereo_max_depth_m / std::cos(off);  // depth limit along the optical axis
        const Eigen::Vector2d dir(std::cos(pose.yaw + off), std::sin(pose.yaw + off));
        const TrueRayHit h = world_.raycast2D(o, dir, range);
        stats.cells_revealed += traceRay(o, o + (h.hit ? h.distance_m + kFaceNudgeM : range) * dir, h.hit, predicted);
        ++stats.rays;
      }
    }
  }
  return stats;
}

int MapPredictor::traceRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool hit,
                           OccupancyGrid2D& grid) const {
  // Exact grid traversal (Amanatides & Woo 1987) in cell units.
  const double inv = 1.0 / grid.resolution();
  const double x0 = (from.x() - grid.origin().x()) * inv;
  const double y0 = (from.y() - grid.origin().y()) * inv;
  const double x1 = (to.x() - grid.origin().x()) * inv;
  const double y1 = (to.y() - grid.origin().y()) * inv;
  int cx = static_cast<int>(std::floor(x0));
  int cy = static_cast<int>(std::floor(y0));
  const int ex = static_cast<int>(std::floor(x1));
  const int ey = static_cast<int>(std::floor(y1));
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int sx = dx > 0.0 ? 1 : -1;
  const int sy = dy > 0.0 ? 1 : -1;
  const double t_dx = dx != 0.0 ? std::abs(1.0 / dx) : kInf;
  const double t_dy = dy != 0.0 ? std::abs(1.0 / dy) : kInf;
  double t_mx = dx > 0.0 ? (cx + 1 - x0) / dx : (dx < 0.0 ? (x0 - cx) / -dx : kInf);
  double t_my = dy > 0.0 ? (cy + 1 - y0) / dy : (dy < 0.0 ? (y0 - cy) / -dy : kInf);
  int revealed = 0;
  const int max_steps = std::abs(ex - cx) + std::abs(ey - cy);
  for (int step = 0; step < max_steps && !(cx == ex && cy == ey); ++step) {
    if (grid.contains(cx, cy) && grid.at(cx, cy) == CellState::kUnknown) {
      grid.set(cx, cy, CellState::kFree);
      ++revealed;
    }
    if (t_mx < t_my) {
      t_mx += t_dx;
      cx += sx;
    } else {
      t_my += t_dy;
      cy += sy;
    }
  }
  if (hit && grid.contains(ex, ey)) {
    if (grid.at(ex, ey) == CellState::kUnknown) ++revealed;
    grid.set(ex, ey, CellState::kOccupied);
  }
  return revealed;
}

}  // namespace aerobat::mapping
