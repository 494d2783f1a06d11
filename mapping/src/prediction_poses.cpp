#include "aerobat/mapping/prediction_poses.hpp"

#include "aerobat/core/pose_extrapolation.hpp"

namespace aerobat::mapping {

SensorPose predictedSensorPose(const core::Trajectory& tracked, const EstimateAt& estimate, core::TimeNs t_ns) {
  SensorPose s;
  if (!tracked.empty() && t_ns <= tracked.tEndNs()) {
    const core::StateVector x = tracked.stateAt(t_ns);
    s.p_W = x.segment<3>(core::sx::kPos);
    s.yaw = x[core::sx::kEuler + 2];
  } else {
    const core::PoseYaw p = core::extrapolatePose(estimate.x, core::nsToSeconds(t_ns - estimate.t_ns));
    s.p_W = p.p_BinW;
    s.yaw = p.yaw;
  }
  return s;
}

std::vector<SensorPose> predictionPoses(const core::Trajectory& tracked, const EstimateAt& estimate,
                                        core::TimeNs t_now_ns, double prediction_s, double rate_hz) {
  const auto pose_at = [&](double t_s) {
    return predictedSensorPose(tracked, estimate, t_now_ns + core::secondsToNs(t_s));
  };
  return MapPredictor::samplePoses(pose_at, prediction_s, rate_hz);
}

}  // namespace aerobat::mapping
