#pragma once
/// \file flight_runner.hpp
/// Test helper: fly a KinematicFlight through a world with the simulator's IMU (100 Hz) and
/// either its landmark camera or its stereo renderer (30 Hz, frames at IMU sample times as in
/// the sim task), run S-UKF-LG and the dead-reckoning baseline side by side, and collect the
/// errors and covariances every `sample_period_s`.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/estimation/imu_dead_reckoning.hpp"
#include "aerobat/estimation/s_ukf_lg.hpp"
#include "aerobat/sim/imu_model.hpp"
#include "aerobat/sim/landmark_camera.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"
#include "flight_fixture.hpp"

namespace aerobat::estimation::testing {

enum class Camera { kLandmarks, kRendered, kNone };

struct RunOptions {
  Camera camera = Camera::kLandmarks;
  std::uint64_t seed = 1;
  FlightProfile profile = hallwayCornerProfile();
  EstimatorOptions estimator;
  bool perturb_initial_state = true;  ///< draw the initial error from the initial covariance
  double camera_rate_hz = 30.0;
  double sample_period_s = 0.5;
};

struct RunSample {
  double t = 0.0;
  Eigen::Vector3d att_err = Eigen::Vector3d::Zero();  ///< world-frame, R_true = exp(e) R_est
  Eigen::Vector3d vel_err = Eigen::Vector3d::Zero();
  Eigen::Vector3d pos_err = Eigen::Vector3d::Zero();
  Matrix9d P = Matrix9d::Identity();  ///< filter covariance of [att, vel, pos]
  double dr_pos_err = 0.0;            ///< dead reckoning

  [[nodiscard]] double neesAtt() const { return att_err.dot(P.block<3, 3>(0, 0).ldlt().solve(att_err)); }
  [[nodiscard]] double neesVel() const { return vel_err.dot(P.block<3, 3>(3, 3).ldlt().solve(vel_err)); }
  [[nodiscard]] double neesPos() const { return pos_err.dot(P.block<3, 3>(6, 6).ldlt().solve(pos_err)); }
};

struct RunResult {
  std::vector<RunSample> samples;
  SUkfLgStats stats;
  EstimatorStatus status;
  double max_pos_err = 0.0;
  [[nodiscard]] const RunSample& last() const { return samples.back(); }
};

inline RunResult runFlight(const sim::World& world, const RunOptions& o) {
  const KinematicFlight flight(o.profile);
  sim::CameraOptions co;
  sim::ImuOptions io;
  io.random_bias_sign = true;  // zero-mean biases with sigma = magnitude: the filter's prior
  sim::ImuModel imu(io, o.seed);
  std::unique_ptr<sim::LandmarkCamera> landmarks;
  std::unique_ptr<sim::StereoCamera> renderer;
  if (o.camera == Camera::kLandmarks) landmarks = std::make_unique<sim::LandmarkCamera>(world, co, o.seed);
  if (o.camera == Camera::kRendered) renderer = std::make_unique<sim::StereoCamera>(world, co, o.seed);

  SUkfLg filter(o.estimator);
  ImuDeadReckoning dead_reckoning;
  NavState init = truthNav(flight.at(0.0), 0);
  dead_reckoning.reset(init);
  if (o.perturb_initial_state) {
    core::Rng rng = core::Rng::stream(o.seed, "initial_error");
    const double sa = o.estimator.initial_attitude_sigma, sv = o.estimator.initial_velocity_sigma,
                 sp = o.estimator.initial_position_sigma;
    const Eigen::Vector3d da(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d dv(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d dp(rng.normal(), rng.normal(), rng.normal());
    init.R_BtoW = core::so3::exp<double>(Eigen::Vector3d(-sa * da)) * init.R_BtoW;
    init.v_W -= sv * dv;
    init.p_W -= sp * dp;
    init.cov_diag << Eigen::Vector3d::Constant(sa * sa), Eigen::Vector3d::Constant(sv * sv),
        Eigen::Vector3d::Constant(sp * sp);
  }
  filter.reset(init);

  RunResult out;
  const core::TimeNs dt = 10 * core::kNsPerMs;
  const core::TimeNs frame_period = core::periodFromRateHz(o.camera_rate_hz);
  const core::TimeNs sample_period = core::secondsToNs(o.sample_period_s);
  core::TimeNs next_frame = 0;
  const auto steps = static_cast<int>(o.profile.duration * 100.0 + 0.5);
  for (int k = 0; k <= steps; ++k) {
    const core::TimeNs t = k * dt;
    const FlightSample s = flight.at(core::nsToSeconds(t));
    const core::ImuSample m = imu.measure(t, s.specific_force_B, s.omega_B);
    filter.addImu(m);
    dead_reckoning.addImu(m);
    if (t >= next_frame) {  // like the sim task: the first tick at or after the frame time
      next_frame += frame_period;
      if (landmarks) {
        sim::LandmarkFrame lf;
        landmarks->observe(t, s.p_W, s.yaw, lf);
        filter.addLandmarks(toFeatureFrame(lf));
      } else if (renderer) {
        filter.addFrame(*renderer->render(t, s.p_W, s.yaw));
      }
    }
    const NavState e = filter.current();
    out.max_pos_err = std::max(out.max_pos_err, (s.p_W - e.p_W).norm());
    if (t % sample_period == 0) {
      RunSample r;
      r.t = core::nsToSeconds(t);
      r.att_err = attitudeError(s.R_BtoW, e.R_BtoW);
      r.vel_err = s.v_W - e.v_W;
      r.pos_err = s.p_W - e.p_W;
      r.P = filter.currentNavCovariance();
      r.dr_pos_err = (s.p_W - dead_reckoning.current().p_W).norm();
      out.samples.push_back(r);
    }
  }
  out.stats = filter.stats();
  out.status = filter.status();
  return out;
}

}  // namespace aerobat::estimation::testing
