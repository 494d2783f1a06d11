#include "aerobat/planning/sensing_gap.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace aerobat::planning {
namespace {

constexpr int kAxisMinCells = 20;
constexpr double kAxisAnisotropy = 4.0;
constexpr double kAxisMinCos = 0.7;

}  // namespace

std::optional<FrontierOpening> frontierOpening(const mapping::OccupancyGrid2D& grid,
                                               const mapping::FrontierSet& frontiers, const Eigen::Vector2d& p_W,
                                               double radius_m) {
  if (frontiers.width != grid.width() || frontiers.height != grid.height()) return std::nullopt;
  const mapping::FrontierGroup* nearest = nullptr;
  double best = radius_m * radius_m;
  for (const mapping::FrontierGroup& g : frontiers.groups) {
    for (const mapping::CellIndex& c : g.cells) {
      const double d2 = (grid.cellCenter(c) - p_W).squaredNorm();
      if (d2 <= best) {
        best = d2;
        nearest = &g;
      }
    }
  }
  if (nearest == nullptr) return std::nullopt;
  Eigen::Vector2d open = Eigen::Vector2d::Zero();
  constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const mapping::CellIndex& c : nearest->cells) {
    for (const auto& d : kSteps) {
      const mapping::CellIndex q{c.col + d[0], c.row + d[1]};
      if (grid.contains(q) && grid.at(q) == mapping::CellState::kUnknown) open += Eigen::Vector2d(d[0], d[1]);
    }
  }
  if (open.norm() < 1e-9) return std::nullopt;
  return FrontierOpening{grid.cellCenter(nearest->nearest_to_mean), open.normalized()};
}

std::optional<Eigen::Vector2d> corridorAxis(const mapping::OccupancyGrid2D& grid,
                                            const mapping::DistanceField2D& field, const Eigen::Vector2d& p_W,
                                            double radius_m) {
  const mapping::CellIndex c = grid.worldToCell(p_W);
  const int r = static_cast<int>(std::ceil(radius_m / grid.resolution()));
  Eigen::Matrix2d tensor = Eigen::Matrix2d::Zero();
  int n = 0;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const mapping::CellIndex q{c.col + dc, c.row + dr};
      if (!grid.contains(q) || grid.at(q) != mapping::CellState::kFree) continue;
      const Eigen::Vector2d x = grid.cellCenter(q);
      if ((x - p_W).squaredNorm() > radius_m * radius_m) continue;
      Eigen::Vector2d g;
      (void)field.distanceAndGradient(x, &g);
      if (g.norm() < 1e-9) continue;
      g.normalize();
      tensor += g * g.transpose();
      ++n;
    }
  }
  if (n < kAxisMinCells) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(tensor / n);  // ascending eigenvalues
  if (eig.eigenvalues()(1) < kAxisAnisotropy * std::max(eig.eigenvalues()(0), 1e-12)) return std::nullopt;
  return Eigen::Vector2d(eig.eigenvectors().col(0).normalized());
}

Eigen::Vector2d wayOn(const FrontierOpening& opening, const std::optional<Eigen::Vector2d>& axis) {
  if (!axis) return opening.normal;
  const double along = axis->dot(opening.normal);
  if (std::abs(along) < kAxisMinCos) return opening.normal;
  return along > 0.0 ? *axis : Eigen::Vector2d(-*axis);
}

}  // namespace aerobat::planning
