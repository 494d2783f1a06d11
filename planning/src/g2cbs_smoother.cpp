#include "aerobat/planning/g2cbs_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aerobat::planning {

namespace g2cbs {
double designDistance(double beta_rad, double kappa_max) noexcept {
  const double c = std::cos(beta_rad);
  return kC4 * std::sin(beta_rad) / (kappa_max * c * c);
}
}  // namespace g2cbs

namespace {

constexpr double kDuplicateM = 1e-6;

std::vector<Eigen::Vector3d> dedupe(const std::vector<Eigen::Vector3d>& in) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(in.size());
  for (const auto& p : in) {
    if (out.empty() || (p - out.back()).norm() > kDuplicateM) out.push_back(p);
  }
  return out;
}

/// Some unit vector perpendicular to `u` (for the degenerate U-turn, where u2 − u1 vanishes).
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& u) {
  const Eigen::Vector3d axis = std::abs(u.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  return u.cross(axis).normalized();
}

/// Largest curvature of a spiral. At the paper's exact k it is κ(1) = (2/3) h sin β / k²;
/// with our gap-closing k it sits marginally (< 10⁻⁴ relative) before u = 1, so search:
/// a coarse scan, then golden-section refinement around the best sample.
double peakCurvature(const PathPiece& spiral) {
  constexpr int kScan = 64;
  int best = kScan;
  double best_k = spiral.curvature(1.0);
  for (int i = 0; i < kScan; ++i) {
    const double k = spiral.curvature(static_cast<double>(i) / kScan);
    if (k > best_k) {
      best_k = k;
      best = i;
    }
  }
  double lo = std::max(0.0, (best - 1.0) / kScan);
  double hi = std::min(1.0, (best + 1.0) / kScan);
  constexpr double kInvPhi = 0.6180339887498949;
  double a = hi - kInvPhi * (hi - lo);
  double b = lo + kInvPhi * (hi - lo);
  double ka = spiral.curvature(a);
  double kb = spiral.curvature(b);
  for (int it = 0; it < 40; ++it) {
    if (ka < kb) {
      lo = a;
      a = b;
      ka = kb;
      b = lo + kInvPhi * (hi - lo);
      kb = spiral.curvature(b);
    } else {
      hi = b;
      b = a;
      kb = ka;
      a = hi - kInvPhi * (hi - lo);
      ka = spiral.curvature(a);
    }
  }
  return std::max({best_k, ka, kb});
}

/// The two spirals of one corner, plus what was done there.
struct Corner {
  CornerInfo info;
  std::array<Eigen::Vector3d, 4> b{};  // B0..B3
  std::array<Eigen::Vector3d, 4> e{};  // E0..E3
};

Corner makeCorner(const Eigen::Vector3d& w0, const Eigen::Vector3d& w1, const Eigen::Vector3d& w2, double avail_in,
                  double avail_out, const SmoothingOptions& opt) {
  Corner c;
  const Eigen::Vector3d u1 = (w0 - w1).normalized();
  const Eigen::Vector3d u2 = (w2 - w1).normalized();
  const double cos_gamma = std::clamp((-u1).dot(u2), -1.0, 1.0);
  const double gamma = std::acos(cos_gamma);
  c.info.turn_angle_rad = gamma;
  if (gamma < opt.straight_angle_rad) {
    c.info.straight = true;
    return c;
  }
  constexpr double kMaxTurn = std::numbers::pi - 1e-6;
  const double beta = 0.5 * std::min(gamma, kMaxTurn);
  const double d_design = g2cbs::designDistance(beta, opt.kappa_max);
  const double d = std::min({d_design, avail_in, avail_out});
  c.info.d_design_m = d_design;
  c.info.d_m = d;
  c.info.shrunk = d < d_design * (1.0 - 1e-12);

  const Eigen::Vector3d diff = u2 - u1;
  const Eigen::Vector3d ud = diff.norm() > 1e-9 ? Eigen::Vector3d(diff.normalized()) : anyPerpendicular(u1);
  const Eigen::Vector3d normal = u1.cross(u2);
  c.info.normal_W = normal.norm() > 1e-12 ? Eigen::Vector3d(normal.normalized()) : u1.cross(ud).normalized();

  const double h = g2cbs::kC3 * d;
  const double g = g2cbs::kC2 * g2cbs::kC3 * d;
  // k closes B3 = E3 on the bisector exactly (see header): |B2 - W1| cos β.
  const double b2_dist = d - g - h;
  const double k = b2_dist * std::cos(beta);
  c.b[0] = w1 + d * u1;
  c.b[1] = c.b[0] - g * u1;
  c.b[2] = c.b[1] - h * u1;
  c.b[3] = c.b[2] + k * ud;
  c.e[0] = w1 + d * u2;
  c.e[1] = c.e[0] - g * u2;
  c.e[2] = c.e[1] - h * u2;
  c.e[3] = c.b[3];  // = E2 − k u_d up to rounding; shared so the path is exactly connected
  c.info.kappa_peak = peakCurvature(PathPiece::spiral(c.b[0], c.b[1], c.b[2], c.b[3], 0));
  return c;
}

}  // namespace

SmoothedPath G2cbsSmoother::smooth(const std::vector<Eigen::Vector3d>& waypoints) const {
  const std::vector<Eigen::Vector3d> w = dedupe(waypoints);
  if (w.empty()) return {};
  if (w.size() == 1) return SmoothedPath(w.front());

  std::vector<PathPiece> pieces;
  std::vector<CornerInfo> corners;
  pieces.reserve(3 * w.size());
  corners.reserve(w.size());
  Eigen::Vector3d cursor = w.front();
  const std::size_t last = w.size() - 1;
  const auto addLine = [&](const Eigen::Vector3d& to) {
    if ((to - cursor).norm() > 1e-9) pieces.push_back(PathPiece::line(cursor, to));
    cursor = to;
  };
  for (std::size_t i = 1; i < last; ++i) {
    const double len_in = (w[i] - w[i - 1]).norm();
    const double len_out = (w[i + 1] - w[i]).norm();
    // A segment shared with another corner gives each half; an end segment is all this corner's.
    const double avail_in = i == 1 ? len_in : 0.5 * len_in;
    const double avail_out = i + 1 == last ? len_out : 0.5 * len_out;
    Corner c = makeCorner(w[i - 1], w[i], w[i + 1], avail_in, avail_out, options_);
    c.info.waypoint = i;
    const int index = static_cast<int>(corners.size());
    if (c.info.straight) {
      addLine(w[i]);
    } else {
      addLine(c.b[0]);
      pieces.push_back(PathPiece::spiral(c.b[0], c.b[1], c.b[2], c.b[3], index));
      pieces.push_back(PathPiece::spiral(c.e[3], c.e[2], c.e[1], c.e[0], index));
      cursor = c.e[0];
    }
    corners.push_back(c.info);
  }
  addLine(w[last]);
  return SmoothedPath(std::move(pieces), std::move(corners));
}

}  // namespace aerobat::planning
