#pragma once
/// \file path_smoothed.hpp
/// A G2-continuous path made of straight pieces and cubic Bézier spirals (the output of
/// G2cbsSmoother, thesis §4.2). Every piece is stored as a cubic Bézier B(u), u ∈ [0, 1]
/// (a line's control points sit at thirds, so its speed is constant and its curvature zero),
/// which keeps evaluation, derivatives and curvature one code path.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace aerobat::planning {

struct PathPiece {
  enum class Kind : std::uint8_t {
    kLine,    ///< straight join between corners
    kSpiral,  ///< one of the two Bézier spirals of a corner
  };

  Kind kind = Kind::kLine;
  std::array<Eigen::Vector3d, 4> ctrl{};  ///< Bézier control points in W, m
  double length_m = 0.0;                 ///< arc length
  int corner = -1;                       ///< index into SmoothedPath::corners() for spirals

  static PathPiece line(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
  static PathPiece spiral(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                          const Eigen::Vector3d& p3, int corner);

  [[nodiscard]] Eigen::Vector3d position(double u) const noexcept;
  /// dB/du.
  [[nodiscard]] Eigen::Vector3d firstDerivative(double u) const noexcept;
  /// d²B/du².
  [[nodiscard]] Eigen::Vector3d secondDerivative(double u) const noexcept;
  /// Unit tangent at u (the chord direction where dB/du vanishes).
  [[nodiscard]] Eigen::Vector3d tangent(double u) const noexcept;
  /// κ = |F' × F''| / |F'|³ (thesis §4.2; independent of the parametrisation), 1/m.
  [[nodiscard]] double curvature(double u) const noexcept;
  /// ∫ |dB/du| du over [u0, u1] (composite Gauss–Legendre, ~1e-12 relative on spirals).
  [[nodiscard]] double arcLength(double u0, double u1) const noexcept;
};

/// What the smoother did at one interior waypoint.
struct CornerInfo {
  std::size_t waypoint = 0;        ///< index into the (de-duplicated) input waypoints
  double turn_angle_rad = 0.0;     ///< γ: heading change at the waypoint
  double d_m = 0.0;                ///< distance from the waypoint to where the spiral starts
  double d_design_m = 0.0;         ///< d that κ_max asks for (d < d_design when shrunk)
  double kappa_peak = 0.0;         ///< largest curvature of the corner's spirals, 1/m
  bool straight = false;           ///< γ below the straight threshold: no spiral
  bool shrunk = false;             ///< d was cut to fit the segments: kappa_peak > κ_max
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< unit normal of the corner's plane
};

/// A value type; const methods are safe from any thread.
class SmoothedPath {
 public:
  SmoothedPath() = default;
  /// A path that is a single point (degenerate input).
  explicit SmoothedPath(const Eigen::Vector3d& point);
  SmoothedPath(std::vector<PathPiece> pieces, std::vector<CornerInfo> corners);

  [[nodiscard]] const std::vector<PathPiece>& pieces() const noexcept { return pieces_; }
  [[nodiscard]] const std::vector<CornerInfo>& corners() const noexcept { return corners_; }
  [[nodiscard]] bool empty() const noexcept { return pieces_.empty(); }
  [[nodiscard]] double length() const noexcept { return length_m_; }
  [[nodiscard]] Eigen::Vector3d start() const noexcept;
  [[nodiscard]] Eigen::Vector3d end() const noexcept;
  [[nodiscard]] Eigen::Vector3d startTangent() const noexcept;
  [[nodiscard]] Eigen::Vector3d endTangent() const noexcept;
  /// Largest corner curvature (0 for a polyline without turns), 1/m.
  [[nodiscard]] double maxCurvature() const noexcept;

 private:
  std::vector<PathPiece> pieces_;
  std::vector<CornerInfo> corners_;
  Eigen::Vector3d point_ = Eigen::Vector3d::Zero();
  double length_m_ = 0.0;
};

}  // namespace aerobat::planning
