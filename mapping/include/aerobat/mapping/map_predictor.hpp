#pragma once
/// \file map_predictor.hpp
/// Perfect map prediction (thesis §6.4.2): the observed map expanded with the observations the
/// sensor will make from the vehicle's future poses along the current trajectory, simulated
/// against the true world. The RRT is then planned on the predicted map (§6.4.2 alone, or with
/// the frontier of the current map, §6.4.3).
///
/// Works on the 2D map the planner uses (a copy of the current slice), not on the OctoMap: a
/// planning cycle needs the predicted grid, and copying the tree each cycle would cost more
/// than the whole prediction. Per simulated ray, cells are walked in the plane (exact grid
/// traversal): unknown cells the ray crosses become free, the cell it ends on (a wall) becomes
/// occupied; known cells the ray crosses keep their state (a perfect ray only crosses truly
/// free cells, so a known-occupied cell there is a mapping error the prediction does not
/// pretend to fix).
///
/// Sensors (both read the true world through a TrueWorldView the app provides):
/// - LIDAR: noiseless scans of the mission's LIDAR (TrueWorldView::lidarScan) from each pose.
/// - Stereo: exact 2D ray casts (TrueWorldView::raycast2D) from the camera over its horizontal
///   field of view at the map plane, `stereo_rays` rays per pose, up to the stereo
///   reconstruction's max depth (converted to a range per ray). It stands for what the stereo
///   pipeline inserts: a planar, LIDAR-like measurement of the walls at the camera height
///   (thesis §6.2).
///
/// Thread safety: not thread-safe (the view's LIDAR owns a generator); one owner (the planning
/// task) calls it. Holds the view by reference: it must outlive the predictor.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"
#include "aerobat/mapping/true_world_view.hpp"
#include "aerobat/model/camera_geometry.hpp"

namespace aerobat::mapping {

/// Sensor position and heading at a future time (the gimbal keeps roll and pitch at zero).
struct SensorPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double yaw = 0.0;  ///< rad
};

enum class PredictionSensor : std::uint8_t { kLidar, kStereo };

struct MapPredictorOptions {
  PredictionSensor sensor = PredictionSensor::kLidar;
  double sensor_rate_hz = 100.0;  ///< how often the predicted sensor fires (the mission's LIDAR or camera rate)
  model::CameraGeometry camera;   ///< used for kStereo: hfov_rad
  double stereo_max_depth_m = 5.0;  ///< StereoReconstructionOptions::max_depth_m
  int stereo_rays = 64;             ///< rays per pose across the camera's hfov
};

/// Statistics of one prediction.
struct PredictionStats {
  int poses = 0;
  int rays = 0;
  int cells_revealed = 0;  ///< unknown cells that became known
};

class MapPredictor {
 public:
  /// Throws std::invalid_argument for stereo_rays < 2 or a non-positive max depth.
  MapPredictor(TrueWorldView& world, const MapPredictorOptions& options);

  /// predicted := current + the simulated observations from `poses` (see file comment).
  /// `predicted` is resized/overwritten (no allocation when it already has current's size).
  PredictionStats predict(const OccupancyGrid2D& current, std::span<const SensorPose> poses,
                          OccupancyGrid2D& predicted);
  [[nodiscard]] OccupancyGrid2D predict(const OccupancyGrid2D& current, std::span<const SensorPose> poses) {
    OccupancyGrid2D out;
    (void)predict(current, poses, out);
    return out;
  }

  /// The future poses at which the sensor would fire over the next prediction_s: one every
  /// 1 / rate_hz (the sensor's rate), from t = 1 / rate_hz to t ≤ prediction_s, read from
  /// `pose_at(t)` (t in s from now, e.g. along the current trajectory).
  [[nodiscard]] static std::vector<SensorPose> samplePoses(const std::function<SensorPose(double)>& pose_at,
                                                           double prediction_s, double rate_hz);
  /// Rate of the configured sensor (what samplePoses should be called with).
  [[nodiscard]] double sensorRateHz() const noexcept { return options_.sensor_rate_hz; }

  [[nodiscard]] const MapPredictorOptions& options() const noexcept { return options_; }

 private:
  /// Walk one ray from `from` in the grid: unknown → free up to `to`, the end cell occupied
  /// when `hit`. Returns cells revealed.
  int traceRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool hit, OccupancyGrid2D& grid) const;

  TrueWorldView& world_;
  MapPredictorOptions options_;
  core::LidarScan scan_;
};

}  // namespace aerobat::mapping
