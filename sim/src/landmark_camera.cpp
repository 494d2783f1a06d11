#include "aerobat/sim/landmark_camera.hpp"

namespace aerobat::sim {

LandmarkCamera::LandmarkCamera(const World& world, const CameraOptions& options, std::uint64_t seed) noexcept
    : world_(world), options_(options), rig_(options.geometry), rng_(core::Rng::stream(seed, "landmarks")) {}

bool LandmarkCamera::lineOfSight(const Eigen::Vector3d& p_CinW, const Eigen::Vector3d& p_W) const noexcept {
  const Eigen::Vector3d d = p_W - p_CinW;
  const double dist = d.norm();
  if (!(dist > 0.0)) return true;
  const RayHit3D hit = world_.raycast3D(p_CinW, d, dist);
  return hit.surface == Surface::kNone || hit.distance >= dist - kSurfaceTolerance;
}

void LandmarkCamera::observe(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_BinW, double yaw,
                             LandmarkFrame& out) noexcept {
  const model::PinholeIntrinsics& k = rig_.intrinsics();
  out.header.t_sample_ns = t_sample_ns;
  out.header.seq = seq_++;
  out.fx = k.fx;
  out.fy = k.fy;
  out.cx = k.cx;
  out.cy = k.cy;
  out.baseline_m = rig_.baseline();
  const model::CameraPose left = model::StereoRig::leftPose(p_BinW, yaw);
  const model::CameraPose right = rig_.rightPose(p_BinW, yaw);
  out.count = 0;
  out.dropped = 0;
  const double sigma = options_.landmark_noise_sigma;
  const auto& landmarks = world_.landmarks();
  for (std::size_t id = 0; id < landmarks.size(); ++id) {
    const Eigen::Vector3d& p = landmarks[id];
    const auto uv_l = rig_.project(left, p);
    if (!uv_l) continue;
    const auto uv_r = rig_.project(right, p);
    if (!uv_r) continue;
    if (!lineOfSight(left.p_CinW, p) || !lineOfSight(right.p_CinW, p)) continue;
    if (out.count == LandmarkFrame::kMaxLandmarks) {
      ++out.dropped;
      continue;
    }
    LandmarkObservation& o = out.observations[static_cast<std::size_t>(out.count++)];
    o.id = static_cast<std::int32_t>(id);
    o.uv_left = *uv_l + sigma * Eigen::Vector2d(rng_.normal(), rng_.normal());
    o.uv_right = *uv_r + sigma * Eigen::Vector2d(rng_.normal(), rng_.normal());
  }
}

}  // namespace aerobat::sim
