#include "aerobat/planning/path_smoothed.hpp"

#include <algorithm>
#include <utility>

namespace aerobat::planning {

namespace {

// 5-point Gauss–Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 5> kGlNodes = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                            0.9061798459386640};
constexpr std::array<double, 5> kGlWeights = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                              0.4786286704993665, 0.2369268850561891};
constexpr int kGlPanels = 4;

}  // namespace

PathPiece PathPiece::line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  PathPiece p;
  p.kind = Kind::kLine;
  p.ctrl = {a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b};
  p.length_m = (b - a).norm();
  return p;
}

PathPiece PathPiece::spiral(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                            const Eigen::Vector3d& p3, int corner) {
  PathPiece p;
  p.kind = Kind::kSpiral;
  p.ctrl = {p0, p1, p2, p3};
  p.corner = corner;
  p.length_m = p.arcLength(0.0, 1.0);
  return p;
}

Eigen::Vector3d PathPiece::position(double u) const noexcept {
  const double v = 1.0 - u;
  return v * v * v * ctrl[0] + 3.0 * v * v * u * ctrl[1] + 3.0 * v * u * u * ctrl[2] + u * u * u * ctrl[3];
}

Eigen::Vector3d PathPiece::firstDerivative(double u) const noexcept {
  const double v = 1.0 - u;
  return 3.0 * (v * v * (ctrl[1] - ctrl[0]) + 2.0 * v * u * (ctrl[2] - ctrl[1]) + u * u * (ctrl[3] - ctrl[2]));
}

Eigen::Vector3d PathPiece::secondDerivative(double u) const noexcept {
  return 6.0 * ((1.0 - u) * (ctrl[2] - 2.0 * ctrl[1] + ctrl[0]) + u * (ctrl[3] - 2.0 * ctrl[2] + ctrl[1]));
}

Eigen::Vector3d PathPiece::tangent(double u) const noexcept {
  const Eigen::Vector3d d = firstDerivative(u);
  const double n = d.norm();
  if (n > 1e-12) return d / n;
  const Eigen::Vector3d chord = ctrl[3] - ctrl[0];
  const double c = chord.norm();
  return c > 0.0 ? Eigen::Vector3d(chord / c) : Eigen::Vector3d::UnitX();
}

double PathPiece::curvature(double u) const noexcept {
  if (kind == Kind::kLine) return 0.0;
  // thesis §4.2: sqrt of the squared cross-product components over |F'|^3.
  const Eigen::Vector3d d1 = firstDerivative(u);
  const Eigen::Vector3d d2 = secondDerivative(u);
  const double speed = d1.norm();
  if (speed < 1e-12) return 0.0;
  return d1.cross(d2).norm() / (speed * speed * speed);
}

double PathPiece::arcLength(double u0, double u1) const noexcept {
  if (kind == Kind::kLine) return (u1 - u0) * length_m;
  double sum = 0.0;
  const double panel = (u1 - u0) / kGlPanels;
  for (int k = 0; k < kGlPanels; ++k) {
    const double mid = u0 + (k + 0.5) * panel;
    for (std::size_t i = 0; i < kGlNodes.size(); ++i) {
      sum += kGlWeights[i] * firstDerivative(mid + 0.5 * panel * kGlNodes[i]).norm();
    }
  }
  return 0.5 * panel * sum;
}

SmoothedPath::SmoothedPath(const Eigen::Vector3d& point) : point_(point) {}

SmoothedPath::SmoothedPath(std::vector<PathPiece> pieces, std::vector<CornerInfo> corners)
    : pieces_(std::move(pieces)), corners_(std::move(corners)) {
  if (!pieces_.empty()) point_ = pieces_.front().ctrl[0];
  for (const auto& p : pieces_) length_m_ += p.length_m;
}

Eigen::Vector3d SmoothedPath::start() const noexcept { return pieces_.empty() ? point_ : pieces_.front().ctrl[0]; }

Eigen::Vector3d SmoothedPath::end() const noexcept { return pieces_.empty() ? point_ : pieces_.back().ctrl[3]; }

Eigen::Vector3d SmoothedPath::startTangent() const noexcept {
  return pieces_.empty() ? Eigen::Vector3d::UnitX() : pieces_.front().tangent(0.0);
}

Eigen::Vector3d SmoothedPath::endTangent() const noexcept {
  return pieces_.empty() ? Eigen::Vector3d::UnitX() : pieces_.back().tangent(1.0);
}

double SmoothedPath::maxCurvature() const noexcept {
  double k = 0.0;
  for (const auto& c : corners_) k = std::max(k, c.kappa_peak);
  return k;
}

}  // namespace aerobat::planning
