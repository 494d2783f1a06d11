#include "aerobat/estimation/msckf_updater.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "aerobat/core/random.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/estimation/state_helper.hpp"

namespace aerobat::estimation {
namespace {

const StereoIntrinsics kRig{171.7, 171.7, 159.5, 119.5, 0.12};

Eigen::Vector4d project(const CameraClone& c, const Eigen::Vector3d& p) {
  Eigen::Vector4d uv;
  EXPECT_TRUE(StereoCameraModel(kRig).project(StereoCameraModel::leftCamera(c.R_BtoW, c.p_W), p, uv));
  return uv;
}

/// Invariant SE(3) error e with a = exp(e) b.
Vector6d cloneError(const CameraClone& a, const CameraClone& b) {
  const Eigen::Vector3d phi = core::so3::log<double>(Eigen::Matrix3d(a.R_BtoW * b.R_BtoW.transpose()));
  Vector6d e;
  e << phi, core::so3::leftJacobianInverse<double>(phi) * (a.p_W - core::so3::exp<double>(phi) * b.p_W);
  return e;
}

/// m clones flying along +x, 0.2 m apart, banked and pitched, with block-diagonal covariance.
FilterState windowOf(int m, double att_sigma, double pos_sigma) {
  FilterState s;
  s.P = Eigen::MatrixXd::Identity(err::kImuDim, err::kImuDim) * 1e-4;
  for (int i = 0; i < m; ++i) {
    s.imu.p_W = Eigen::Vector3d(0.2 * i, 0.0, 1.5);
    s.imu.R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(0.3, -0.1, 0.03 * i));
    StateHelper::augmentClone(s, static_cast<std::uint64_t>(i + 1));
    const int o = FilterState::cloneOffset(i);
    s.P.block(o, 0, 6, s.dim()).setZero();
    s.P.block(0, o, s.dim(), 6).setZero();
    s.P.block<6, 6>(o, o).diagonal() << Eigen::Vector3d::Constant(att_sigma * att_sigma),
        Eigen::Vector3d::Constant(pos_sigma * pos_sigma);
  }
  return s;
}

TEST(MsckfUpdater, UnscentedJacobianMatchesFiniteDifferences) {
  UpdaterOptions o;  // default alpha: small sigma-point spread
  const MsckfUpdater updater(o, 10);
  CameraClone c;
  c.R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(0.4, -0.2, 0.7));
  c.p_W = Eigen::Vector3d(3.0, 1.0, 1.5);
  const Eigen::Vector3d p_f = c.p_W + core::eulerToRotation<double>(Eigen::Vector3d(0, 0, 0.7)) *
                                          Eigen::Vector3d(4.0, 0.8, 0.6);
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  P(0, 1) = P(1, 0) = 3e-5;
  Eigen::Vector4d y;
  Eigen::Matrix<double, 4, 6> H;
  ASSERT_TRUE(updater.linearizeObservation(c, P, p_f, StereoCameraModel(kRig), y, H));
  EXPECT_LT((y - project(c, p_f)).norm(), 1e-6);  // predicted measurement: h at the mean
  const double eps = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Vector6d xi = Vector6d::Zero();
    xi[j] = eps;
    const Eigen::Vector4d d =
        (project(StateHelper::perturbed(c, xi), p_f) - project(StateHelper::perturbed(c, -xi), p_f)) / (2 * eps);
    EXPECT_LT((H.col(j) - d).norm(), 1e-4 * (1.0 + d.norm())) << "column " << j;
  }
}

TEST(MsckfUpdater, GimbalHidesRollAndPitchOfALevelBody) {
  // Level body at the world origin (where the right-invariant phi does not also move the
  // position, p = exp(phi) p_est + ...): world-frame roll/pitch errors do not move the
  // gimballed camera at first order; yaw (phi_z) and position do.
  const MsckfUpdater updater(UpdaterOptions{}, 10);
  CameraClone c;
  c.R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(0.0, 0.0, 0.5));
  c.p_W = Eigen::Vector3d::Zero();
  const Eigen::Vector3d p_f(5.0, 3.0, 0.5);
  Eigen::Vector4d y;
  Eigen::Matrix<double, 4, 6> H;
  ASSERT_TRUE(updater.linearizeObservation(c, Eigen::Matrix<double, 6, 6>::Identity() * 1e-4, p_f,
                                           StereoCameraModel(kRig), y, H));
  EXPECT_LT(H.leftCols<2>().norm(), 1e-3);
  EXPECT_GT(H.col(2).norm(), 10.0);
  EXPECT_GT(H.rightCols<3>().norm(), 10.0);
}

TEST(MsckfUpdater, ProjectedResidualIsChiSquaredOnConsistentData) {
  // Clone errors drawn from the filter's covariance and pixel noise at the modelled sigma:
  // the normalised innovation of each feature follows chi^2(4m - 3).
  UpdaterOptions o;
  o.feature_noise_px = 0.5;
  const int m = 8;
  core::Rng rng(11);
  double nis = 0.0;
  int dof = 0, gated = 0, total = 0;
  for (int trial = 0; trial < 300; ++trial) {
    FilterState s = windowOf(m, 2e-3, 0.02);
    std::vector<CameraClone> truth = s.clones;
    for (int i = 0; i < m; ++i) {
      Vector6d xi;
      for (int j = 0; j < 6; ++j) xi[j] = std::sqrt(s.P(15 + 6 * i + j, 15 + 6 * i + j)) * rng.normal();
      truth[static_cast<std::size_t>(i)] = StateHelper::perturbed(s.clones[static_cast<std::size_t>(i)], xi);
    }
    const Eigen::Vector3d p_f(1.6 + rng.uniform(1.0, 15.0), rng.uniform(-1.6, 1.6), rng.uniform(0.2, 2.8));
    FeatureTrack track;
    track.id = trial;
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector4d uv = project(truth[static_cast<std::size_t>(i)], p_f);
      FeatureObservation ob;
      ob.clone_id = static_cast<std::uint64_t>(i + 1);
      ob.uv_left = uv.head<2>() + o.feature_noise_px * Eigen::Vector2d(rng.normal(), rng.normal());
      ob.uv_right = uv.tail<2>() + o.feature_noise_px * Eigen::Vector2d(rng.normal(), rng.normal());
      track.observations.push_back(ob);
    }
    MsckfUpdater updater(o, m + 1);
    std::vector<std::int64_t> used;
    const UpdateStats st = updater.update(s, {track}, StereoCameraModel(kRig), used);
    nis += st.nis_sum;
    dof += st.nis_dof;
    gated += st.gated;
    total += st.candidates;
  }
  const double mean = nis / dof;
  std::cout << "mean NIS/dof " << mean << ", gated " << gated << "/" << total << "\n";
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_LT(gated, total / 10);  // 5 % expected at the 95 % gate
}

TEST(MsckfUpdater, UpdateMovesClonesTowardsTheTruthAndShrinksCovariance) {
  UpdaterOptions o;
  o.feature_noise_px = 0.5;
  const int m = 6;
  FilterState s = windowOf(m, 3e-3, 0.03);
  core::Rng rng(5);
  std::vector<CameraClone> truth = s.clones;
  // A common error (unobservable: shared by every clone) plus individual ones.
  Vector6d common;
  common << 0, 0, 0.01, 0.03, -0.02, 0.01;
  for (int i = 0; i < m; ++i) {
    Vector6d xi;
    for (int j = 0; j < 6; ++j) xi[j] = (j < 3 ? 3e-3 : 0.03) * rng.normal();
    truth[static_cast<std::size_t>(i)] = StateHelper::perturbed(s.clones[static_cast<std::size_t>(i)], xi);
  }
  std::vector<FeatureTrack> tracks;
  for (int f = 0; f < 40; ++f) {
    const Eigen::Vector3d p_f(3.0 + rng.uniform(0.0, 8.0), rng.uniform(-1.6, 1.6), rng.uniform(0.2, 2.8));
    FeatureTrack t;
    t.id = f;
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector4d uv = project(truth[static_cast<std::size_t>(i)], p_f);
      FeatureObservation ob;
      ob.clone_id = static_cast<std::uint64_t>(i + 1);
      ob.uv_left = uv.head<2>() + 0.5 * Eigen::Vector2d(rng.normal(), rng.normal());
      ob.uv_right = uv.tail<2>() + 0.5 * Eigen::Vector2d(rng.normal(), rng.normal());
      t.observations.push_back(ob);
    }
    tracks.push_back(t);
  }
  // Relative errors (w.r.t. clone 0) are what the camera observes.
  auto relativeError = [&](const FilterState& st) {
    double e = 0.0;
    const Vector6d e0 = cloneError(truth[0], st.clones[0]);
    for (int i = 1; i < m; ++i) {
      e += (cloneError(truth[static_cast<std::size_t>(i)], st.clones[static_cast<std::size_t>(i)]) - e0).squaredNorm();
    }
    return std::sqrt(e);
  };
  const double before = relativeError(s);
  const Eigen::VectorXd var_before = s.P.diagonal();
  MsckfUpdater updater(o, m + 1);
  std::vector<std::int64_t> used;
  const UpdateStats st = updater.update(s, tracks, StereoCameraModel(kRig), used);
  EXPECT_GE(st.used, 36);
  EXPECT_EQ(static_cast<int>(used.size()), st.used);
  EXPECT_EQ(st.residual_rows, st.used * (4 * m - 3));
  EXPECT_LT(relativeError(s), 0.3 * before);
  EXPECT_TRUE((s.P.diagonal().array() <= var_before.array() + 1e-15).all());
  EXPECT_LT((s.P - s.P.transpose()).norm(), 1e-12);
  EXPECT_EQ(StateHelper::check(s, 100.0), DivergenceReason::kNone);
}

TEST(MsckfUpdater, RejectsAnOutlierTrackByTheGate) {
  UpdaterOptions o;
  const int m = 5;
  FilterState s = windowOf(m, 1e-3, 0.01);
  const Eigen::Vector3d p_f(6.0, 1.0, 2.0);
  FeatureTrack t;
  t.id = 1;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector4d uv = project(s.clones[static_cast<std::size_t>(i)], p_f);
    FeatureObservation ob;
    ob.clone_id = static_cast<std::uint64_t>(i + 1);
    ob.uv_left = uv.head<2>() + Eigen::Vector2d(i == 2 ? 6.0 : 0.0, 0.0);  // a 6 px jump in one frame
    ob.uv_right = uv.tail<2>() + Eigen::Vector2d(i == 2 ? 6.0 : 0.0, 0.0);
    t.observations.push_back(ob);
  }
  MsckfUpdater updater(o, m + 1);
  std::vector<std::int64_t> used;
  const FilterState before = s;
  const UpdateStats st = updater.update(s, {t}, StereoCameraModel(kRig), used);
  EXPECT_EQ(st.gated + st.triangulation_failed, 1);
  EXPECT_TRUE(used.empty());
  EXPECT_TRUE(s.P.isApprox(before.P));
}

}  // namespace
}  // namespace aerobat::estimation
