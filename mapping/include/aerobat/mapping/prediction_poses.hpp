#pragma once
/// \file prediction_poses.hpp
/// Where the sensor will fire over the next prediction_s (thesis §6.4.2): along the trajectory
/// being tracked while it lasts, past its end (or before the first plan) the estimate
/// extrapolated at constant body velocity and yaw rate (core::extrapolatePose). Both the LIDAR
/// and the gimballed stereo rig's left camera sit at the vehicle's centre of mass with its
/// heading, so the sensor pose is the vehicle's position and yaw.

#include <vector>

#include "aerobat/core/time.hpp"
#include "aerobat/core/trajectory.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/mapping/map_predictor.hpp"

namespace aerobat::mapping {

/// The vehicle's state estimate and the time it refers to.
struct EstimateAt {
  core::StateVector x = core::StateVector::Zero();
  core::TimeNs t_ns = 0;
};

/// Sensor pose at `t_ns`: from `tracked` if it covers t_ns, else `estimate` extrapolated.
[[nodiscard]] SensorPose predictedSensorPose(const core::Trajectory& tracked, const EstimateAt& estimate,
                                             core::TimeNs t_ns);

/// MapPredictor::samplePoses over predictedSensorPose from `t_now_ns` on.
[[nodiscard]] std::vector<SensorPose> predictionPoses(const core::Trajectory& tracked, const EstimateAt& estimate,
                                                      core::TimeNs t_now_ns, double prediction_s, double rate_hz);

}  // namespace aerobat::mapping
