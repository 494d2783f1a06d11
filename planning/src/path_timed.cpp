#include "aerobat/planning/path_timed.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace aerobat::planning {

TimedPath::TimedPath(SmoothedPath path, const SpeedOptions& speed) : path_(std::move(path)), speed_(speed) {
  const auto& pieces = path_.pieces();
  if (pieces.empty()) {
    PathSample only;
    only.p_W = path_.start();
    only.v_mps = speedForCurvature(0.0);
    samples_.push_back(only);
    return;
  }
  samples_.reserve(static_cast<std::size_t>(path_.length() / std::max(speed_.sample_ds_m, 1e-4)) + 2 * pieces.size() + 1);
  double s_base = 0.0;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    samplePiece(static_cast<int>(k), s_base);
    s_base += pieces[k].length_m;
  }
  PathSample end;
  end.piece = static_cast<int>(pieces.size()) - 1;
  end.u = 1.0;
  end.s_m = s_base;
  end.kappa = pieces.back().curvature(1.0);
  end.p_W = pieces.back().ctrl[3];
  samples_.push_back(end);

  for (auto& smp : samples_) smp.v_mps = speedForCurvature(smp.kappa);
  // thesis §4.2: t = ∫ ds / v, trapezoidal on the samples.
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    const double ds = samples_[i].s_m - samples_[i - 1].s_m;
    samples_[i].t_s = samples_[i - 1].t_s + 0.5 * ds * (1.0 / samples_[i - 1].v_mps + 1.0 / samples_[i].v_mps);
  }
}

void TimedPath::samplePiece(int index, double s_base) {
  const PathPiece& piece = path_.pieces()[static_cast<std::size_t>(index)];
  const double ds_max = std::max(speed_.sample_ds_m, 1e-4);
  const int n = std::max(1, static_cast<int>(std::ceil(piece.length_m / ds_max - 1e-9)));
  const double step = piece.length_m / n;
  double u = 0.0;
  double s_local = 0.0;  // arc length at u
  for (int j = 0; j < n; ++j) {
    const double target = j * step;
    if (piece.kind == PathPiece::Kind::kLine) {
      u = static_cast<double>(j) / n;
      s_local = target;
    } else {
      // Newton on s(u) = target, starting from the previous sample.
      double guess = std::min(1.0, u + (target - s_local) / std::max(piece.firstDerivative(u).norm(), 1e-9));
      for (int it = 0; it < 4; ++it) {
        const double err = s_local + piece.arcLength(u, guess) - target;
        guess = std::clamp(guess - err / std::max(piece.firstDerivative(guess).norm(), 1e-9), 0.0, 1.0);
      }
      s_local += piece.arcLength(u, guess);
      u = guess;
    }
    PathSample smp;
    smp.piece = index;
    smp.u = u;
    smp.s_m = s_base + s_local;
    smp.kappa = piece.curvature(u);
    smp.p_W = piece.position(u);
    samples_.push_back(smp);
  }
}

double TimedPath::speedForCurvature(double kappa) const noexcept {
  return std::max(speed_.v_min_mps, speed_.v_max_mps - speed_.curvature_gain * kappa);
}

TimedPath::Locus TimedPath::between(std::size_t i, double frac) const {
  Locus l;
  l.i = i;
  l.frac = frac;
  const PathSample& a = samples_[i];
  l.piece = a.piece;
  if (i + 1 >= samples_.size()) {
    l.u = a.u;
    l.frac = 0.0;
    return l;
  }
  const PathSample& b = samples_[i + 1];
  const double u_end = b.piece == a.piece ? b.u : 1.0;
  l.u = a.u + frac * (u_end - a.u);
  const PathPiece& piece = path_.pieces()[static_cast<std::size_t>(a.piece)];
  if (piece.kind == PathPiece::Kind::kSpiral && frac > 0.0 && frac < 1.0) {
    // u is not proportional to s on a spiral: refine so that the arc length from sample i is
    // exactly frac of the interval (keeps the speed along positionAt(t) continuous).
    const double target = frac * (b.s_m - a.s_m);
    for (int it = 0; it < 2; ++it) {
      const double err = piece.arcLength(a.u, l.u) - target;
      l.u = std::clamp(l.u - err / std::max(piece.firstDerivative(l.u).norm(), 1e-9), a.u, u_end);
    }
  }
  return l;
}

TimedPath::Locus TimedPath::locateTime(double t_s) const {
  if (samples_.size() < 2 || !(t_s > 0.0)) return between(0, 0.0);
  if (t_s >= duration()) return between(samples_.size() - 2, 1.0);
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                   [](double t, const PathSample& s) { return t < s.t_s; });
  const std::size_t i = static_cast<std::size_t>(it - samples_.begin()) - 1;
  const double dt = samples_[i + 1].t_s - samples_[i].t_s;
  return between(i, dt > 0.0 ? (t_s - samples_[i].t_s) / dt : 0.0);
}

TimedPath::Locus TimedPath::locateArc(double s_m) const {
  if (samples_.size() < 2 || !(s_m > 0.0)) return between(0, 0.0);
  if (s_m >= length()) return between(samples_.size() - 2, 1.0);
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), s_m,
                                   [](double s, const PathSample& smp) { return s < smp.s_m; });
  const std::size_t i = static_cast<std::size_t>(it - samples_.begin()) - 1;
  const double ds = samples_[i + 1].s_m - samples_[i].s_m;
  return between(i, ds > 0.0 ? (s_m - samples_[i].s_m) / ds : 0.0);
}

Eigen::Vector3d TimedPath::positionAt(double t_s) const {
  if (samples_.empty()) return Eigen::Vector3d::Zero();
  const Locus l = locateTime(t_s);
  if (l.piece < 0) return samples_.front().p_W;
  return path_.pieces()[static_cast<std::size_t>(l.piece)].position(l.u);
}

Eigen::Vector3d TimedPath::tangentAt(double t_s) const {
  if (samples_.empty() || samples_.front().piece < 0) return Eigen::Vector3d::Zero();
  const Locus l = locateTime(t_s);
  return path_.pieces()[static_cast<std::size_t>(l.piece)].tangent(l.u);
}

double TimedPath::speedAt(double t_s) const {
  if (samples_.empty()) return 0.0;
  if (samples_.front().piece < 0) return samples_.front().v_mps;
  // Exact v(κ) at the located point (κ changes steeply where the spirals meet, so
  // interpolating v between samples would blunt the slow-down there).
  const Locus l = locateTime(t_s);
  return speedForCurvature(path_.pieces()[static_cast<std::size_t>(l.piece)].curvature(l.u));
}

Eigen::Vector3d TimedPath::velocityAt(double t_s) const { return tangentAt(t_s) * speedAt(t_s); }

double TimedPath::curvatureAt(double t_s) const {
  if (samples_.empty() || samples_.front().piece < 0) return 0.0;
  const Locus l = locateTime(t_s);
  return path_.pieces()[static_cast<std::size_t>(l.piece)].curvature(l.u);
}

double TimedPath::sAt(double t_s) const {
  if (samples_.empty()) return 0.0;
  const Locus l = locateTime(t_s);
  if (l.i + 1 >= samples_.size()) return samples_[l.i].s_m;
  return samples_[l.i].s_m + l.frac * (samples_[l.i + 1].s_m - samples_[l.i].s_m);
}

double TimedPath::tAt(double s_m) const {
  if (samples_.empty()) return 0.0;
  const Locus l = locateArc(s_m);
  if (l.i + 1 >= samples_.size()) return samples_[l.i].t_s;
  return samples_[l.i].t_s + l.frac * (samples_[l.i + 1].t_s - samples_[l.i].t_s);
}

double TimedPath::minClearance(const mapping::DistanceField2D& field) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : samples_) best = std::min(best, field.distance(s.p_W.x(), s.p_W.y()));
  return best;
}

std::vector<Eigen::Vector3d> guidePositions(const TimedPath& path, double t_on_path_s, const Eigen::Vector3d& p_end_W,
                                            double t_extra_s, int intervals) {
  std::vector<Eigen::Vector3d> out;
  const int n = std::max(intervals, 1);
  out.reserve(static_cast<std::size_t>(n) + 1);
  const Eigen::Vector3d p_on_path = path.positionAt(t_on_path_s);
  const double t_total = t_on_path_s + std::max(t_extra_s, 0.0);
  for (int k = 0; k <= n; ++k) {
    const double tau = t_total * k / n;
    if (!(t_extra_s > 0.0) || tau <= t_on_path_s) {
      out.push_back(path.positionAt(std::min(tau, t_on_path_s)));
    } else {
      out.push_back(p_on_path + (p_end_W - p_on_path) * std::min((tau - t_on_path_s) / t_extra_s, 1.0));
    }
  }
  return out;
}

}  // namespace aerobat::planning
