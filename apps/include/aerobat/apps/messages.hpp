#pragma once
/// \file messages.hpp
/// Messages between the stack's tasks (DESIGN.md §3: each carries t_sample, t_publish, seq).
/// Fixed-size ones travel by value; big or shared ones as std::shared_ptr<const T>.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/sensor_data.hpp"
#include "aerobat/core/trajectory.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::apps {

struct RecordedProblem;  // problem_log.hpp

/// The simulator's ground truth at one sim step.
struct TruthSample {
  core::MsgHeader header;
  core::StateVector x = core::StateVector::Zero();
  core::InputVector u_applied = core::InputVector::Zero();  ///< after the airframe's limits
  double clearance_m = 0.0;  ///< distance of the c.o.m. to the nearest wall, floor or ceiling
};

/// The estimator's state at t_sample, with the actuator entries from servo feedback.
struct EstimateMsg {
  core::MsgHeader header;
  core::StateVector x = core::StateVector::Zero();
  /// Variances of [attitude (rad²), velocity, position]; zero for the truth pass-through.
  Eigen::Matrix<double, 9, 1> cov_diag = Eigen::Matrix<double, 9, 1>::Zero();
  /// Full attitude and position blocks of the covariance (the NEES); zero when not tracked.
  Eigen::Matrix3d cov_attitude = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d cov_position = Eigen::Matrix3d::Zero();
  bool valid = false;
  /// Perception (the camera frames the estimator saw, or the landmark camera's with truth):
  /// the newest frame's tracked features and Σσ (θ from their pixels, feature_window.hpp),
  /// and running sums over every frame since the start, so a flight's per-frame means are
  /// visibility_sum / frames and features_sum / frames.
  int features_tracked = 0;
  double visibility = 0.0;
  std::uint64_t frames = 0;
  double visibility_sum = 0.0;
  double features_sum = 0.0;
};

/// Features the estimator saw within the visibility window, in the estimate's world frame,
/// newest first: the l_i of the visibility cost (thesis eq. 5.2).
struct FeatureMapMsg {
  core::MsgHeader header;  ///< t_sample_ns = the estimation cycle's release; seq = frames seen
  std::vector<Eigen::Vector3d> p_W;
};

/// The control task's output.
struct CommandMsg {
  core::MsgHeader header;
  core::InputVector u = core::InputVector::Zero();
  std::uint64_t policy_seq = 0;  ///< planning cycle of the policy in use; 0 when holding
  bool holding = true;           ///< no valid policy: level-flight hold
};

/// What one planning cycle did, for telemetry, the report and summary.json.
struct PlanRecord {
  core::MsgHeader header;
  bool feasible = false;
  double solve_ms = 0.0;      ///< transcription solve time
  double cycle_ms = 0.0;      ///< whole planning cycle
  double max_defect = 0.0;
  double max_obstacle_violation_m = 0.0;
  double rrt_ms = 0.0;              ///< RRT phase (or the fast path's check)
  bool rrt_reused = false;          ///< the previous cycle's path was reused
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();    ///< predicted start position
  Eigen::Vector3d horizon_W = Eigen::Vector3d::Zero();  ///< horizon point (before clearance push)
  double horizon_speed_mps = 0.0;
  std::string horizon_rule;         ///< planning::horizonRuleName
  int iterations = 0;               ///< transcription solver iterations
  std::string seed;                 ///< "warm" (the previous plan), "cold" (the RRT guide), "" (no solve)
  std::string failure;              ///< why the cycle was infeasible (empty when feasible)
  bool recovery = false;            ///< the transcription posed the recovery box (planner.recovery)
  double exit_heading_rad = std::numeric_limits<double>::quiet_NaN();  ///< the policy's exit heading (NaN: none or no policy)
  double map_age_s = 0.0;  ///< age of the map's newest sensor data at the cycle (0: known map)
  /// The visibility cost (when on): features in the problem, Σ_k Σ_i σ of the first feasible
  /// iterate and of the plan, and the iterations spent on the cost.
  int features = 0;
  double visibility_first_feasible = 0.0;
  double visibility = 0.0;
  int visibility_iterations = 0;
  std::vector<Eigen::Vector3d> rrt_path;
  std::vector<Eigen::Vector3d> smoothed_path;  ///< sampled
  core::Trajectory trajectory;                 ///< empty when the cycle produced none
  /// The transcription problem as posed, with its field's source (`--record-problems`); null
  /// when not recording or when the cycle posed none.
  std::shared_ptr<const RecordedProblem> problem;
};

}  // namespace aerobat::apps
