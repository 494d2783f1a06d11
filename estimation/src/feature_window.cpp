#include "aerobat/estimation/feature_window.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aerobat::estimation {

bool triangulateStereo(const StereoIntrinsics& k, const StereoFeature& f, const model::CameraPose& cam,
                       Eigen::Vector3d& p_W) noexcept {
  if (!k.valid()) return false;
  const double disparity = f.uv_left.x() - f.uv_right.x();
  if (!(disparity >= kMinTriangulationDisparityPx)) return false;
  const double z = k.fx * k.baseline_m / disparity;
  const Eigen::Vector3d p_C((f.uv_left.x() - k.cx) * z / k.fx, (f.uv_left.y() - k.cy) * z / k.fy, z);
  p_W = cam.R_CtoW * p_C + cam.p_CinW;
  return p_W.allFinite();
}

double visibilityOfAngle(double theta_rad, double theta_max_rad) noexcept {
  if (!(theta_rad >= 0.0 && theta_rad < theta_max_rad)) return 0.0;
  return 0.5 * (std::cos(std::numbers::pi / theta_max_rad * theta_rad) + 1.0);
}

double frameVisibility(const FeatureFrame& frame, double theta_max_rad) noexcept {
  const StereoIntrinsics& k = frame.intrinsics;
  if (!k.valid()) return 0.0;
  double sum = 0.0;
  for (const StereoFeature& f : frame.features) {
    const double r = std::hypot(f.uv_left.x() - k.cx, f.uv_left.y() - k.cy);
    sum += visibilityOfAngle(std::atan(r / k.fx), theta_max_rad);
  }
  return sum;
}

void FeatureWindow::add(const FeatureFrame& frame, const model::CameraPose& cam) {
  const core::TimeNs t = frame.header.t_sample_ns;
  for (const StereoFeature& f : frame.features) {
    Eigen::Vector3d p;
    if (!triangulateStereo(frame.intrinsics, f, cam, p)) continue;
    // One entry per id: drop its older observation, append the new one (the list stays in
    // time order).
    const auto old = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.id == f.id; });
    if (old != entries_.end()) entries_.erase(old);
    entries_.push_back({f.id, t, p});
  }
}

std::vector<Eigen::Vector3d> FeatureWindow::recent(core::TimeNs t_ns, std::size_t max_count) {
  const core::TimeNs oldest = t_ns - window_ns_;
  const auto keep = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.t_ns >= oldest; });
  entries_.erase(entries_.begin(), keep);
  std::vector<Eigen::Vector3d> out;
  out.reserve(std::min(max_count, entries_.size()));
  // Newest first; within one frame (equal times) in the frame's order.
  auto it = entries_.end();
  while (it != entries_.begin() && out.size() < max_count) {
    auto frame_end = it;
    const core::TimeNs t = std::prev(it)->t_ns;
    while (it != entries_.begin() && std::prev(it)->t_ns == t) --it;
    if (it->t_ns > t_ns) continue;  // a frame newer than t_ns: not yet
    for (auto e = it; e != frame_end && out.size() < max_count; ++e) out.push_back(e->p_W);
  }
  return out;
}

}  // namespace aerobat::estimation
