#include "aerobat/planning/frontier_choice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerobat::planning {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Per-cell passability of the two passes (FrontierChooser::passable_).
constexpr std::uint8_t kPassD = 1;  ///< known free with clearance
constexpr std::uint8_t kPassH = 2;  ///< not a known obstacle, with clearance

/// 8-connected Dijkstra from `start` over the cells whose `passable` byte has `bit` (the
/// start cell itself always). `dist` gets metres per cell (infinity where not reached).
/// `settled(i)` is called once per cell index as its distance becomes final; returning true
/// stops the search there, leaving every distance settled so far exact (the rest are upper
/// bounds or infinity).
///
/// Two FIFO queues, one per step length (straight, diagonal), replace the heap: cells are
/// expanded in non-decreasing distance, and d + step is monotone in d (also in float), so
/// each queue receives its entries in sorted order and the smaller head is the global
/// minimum. Each (distance, cell) pair is pushed at most once (only strict improvements are
/// pushed), so `settled` sees a cell once.
template <typename Settled>
void dijkstra(const mapping::OccupancyGrid2D& grid, const mapping::CellIndex& start,
              const std::vector<std::uint8_t>& passable, std::uint8_t bit, Settled settled, std::vector<float>& dist,
              std::vector<OpenCell>& straight_q, std::vector<OpenCell>& diagonal_q) {
  const int w = grid.width();
  const int h = grid.height();
  const double res = grid.resolution();
  dist.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), kInf);
  if (!grid.contains(start)) return;
  straight_q.clear();
  diagonal_q.clear();
  std::size_t head_s = 0;
  std::size_t head_d = 0;
  const std::size_t i0 = static_cast<std::size_t>(start.row) * static_cast<std::size_t>(w) +
                         static_cast<std::size_t>(start.col);
  dist[i0] = 0.0F;
  straight_q.push_back({0.0F, static_cast<std::uint32_t>(i0)});
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const auto straight = static_cast<float>(res);
  const auto diag = static_cast<float>(res * std::sqrt(2.0));
  while (head_s < straight_q.size() || head_d < diagonal_q.size()) {
    const bool take_s = head_d >= diagonal_q.size() ||
                        (head_s < straight_q.size() && !(diagonal_q[head_d].d < straight_q[head_s].d));
    const OpenCell top = take_s ? straight_q[head_s++] : diagonal_q[head_d++];
    const float d = top.d;
    const std::size_t i = top.i;
    if (d > dist[i]) continue;
    if (settled(i)) return;
    const int col = static_cast<int>(i % static_cast<std::size_t>(w));
    const int row = static_cast<int>(i / static_cast<std::size_t>(w));
    for (int k = 0; k < 8; ++k) {
      const int nc = col + kDc[k];
      const int nr = row + kDr[k];
      if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
      const std::size_t j = static_cast<std::size_t>(nr) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nc);
      if ((passable[j] & bit) == 0) continue;
      const float nd = d + (k < 4 ? straight : diag);
      if (nd < dist[j]) {
        dist[j] = nd;
        (k < 4 ? straight_q : diagonal_q).push_back({nd, static_cast<std::uint32_t>(j)});
      }
    }
  }
}

}  // namespace

std::optional<FrontierChoice> FrontierChooser::choose(const mapping::OccupancyGrid2D& grid,
                                                      const mapping::DistanceField2D& field,
                                                      const mapping::FrontierSet& frontiers,
                                                      const Eigen::Vector2d& p_vehicle_W,
                                                      const Eigen::Vector2d& heading_W,
                                                      const Eigen::Vector2d& goal_W) {
  if (grid.empty() || frontiers.empty() || frontiers.width != grid.width() || frontiers.height != grid.height()) {
    return std::nullopt;
  }
  const int w = grid.width();
  const auto idx = [w](int col, int row) {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(col);
  };
  // Passability of both passes, once per call (each cell is tested by up to 8 neighbours).
  passable_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(grid.height()));
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < w; ++col) {
      const mapping::CellState s = grid.at(col, row);
      std::uint8_t p = 0;
      if (s != mapping::CellState::kOccupied && field.cellValue(col, row) >= options_.clearance_m) {
        p = s == mapping::CellState::kFree ? static_cast<std::uint8_t>(kPassD | kPassH) : kPassH;
      }
      passable_[idx(col, row)] = p;
    }
  }
  // D: from the vehicle over known free cells with clearance.
  dijkstra(grid, grid.worldToCell(p_vehicle_W), passable_, kPassD, [](std::size_t) { return false; }, dist_,
           open_straight_, open_diagonal_);
  // A goal the vehicle can reach through known free space needs no frontier: the RRT goes to it.
  const mapping::CellIndex goal_cell = grid.worldToCell(goal_W);
  if (grid.contains(goal_cell) && std::isfinite(dist_[idx(goal_cell.col, goal_cell.row)])) {
    previous_.reset();
    return std::nullopt;
  }
  // H: from the goal over every cell that is not a known obstacle (unknown counts as free),
  // with clearance: the way on through unseen space, around the walls already seen. Only the
  // frontier cells the vehicle can reach need H, so the search stops once all of those are
  // settled (their values are then the full search's, bit for bit).
  needed_.assign(dist_.size(), 0);
  std::size_t unsettled = 0;
  for (const auto& group : frontiers.groups) {
    for (const auto& c : group.cells) {
      const std::size_t i = idx(c.col, c.row);
      if (std::isfinite(dist_[i]) && needed_[i] == 0) {
        needed_[i] = 1;
        ++unsettled;
      }
    }
  }
  if (unsettled == 0) return std::nullopt;  // no frontier cell is reachable
  dijkstra(grid, grid.worldToCell(goal_W), passable_, kPassH,
           [&](std::size_t i) { return needed_[i] != 0 && --unsettled == 0; }, to_goal_, open_straight_,
           open_diagonal_);

  // Per group: least cost, its cell, D there.
  struct Best {
    double cost = std::numeric_limits<double>::infinity();
    Eigen::Vector2d cell = Eigen::Vector2d::Zero();
    double path = 0.0;
  };
  std::vector<Best> best(frontiers.groups.size());
  for (std::size_t gi = 0; gi < frontiers.groups.size(); ++gi) {
    for (const auto& c : frontiers.groups[gi].cells) {
      const std::size_t i = idx(c.col, c.row);
      if (!std::isfinite(dist_[i])) continue;
      // A goal outside the grid, or walled in by what is known: the straight line on.
      const double h = std::isfinite(to_goal_[i]) ? static_cast<double>(to_goal_[i]) : (goal_W - grid.cellCenter(c)).norm();
      const double cost = static_cast<double>(dist_[i]) + h;
      if (cost < best[gi].cost) best[gi] = {cost, grid.cellCenter(c), static_cast<double>(dist_[i])};
    }
  }

  const bool filter_ahead = heading_W.norm() > 1e-6;
  const Eigen::Vector2d fwd = filter_ahead ? heading_W.normalized() : Eigen::Vector2d::Zero();
  std::optional<FrontierChoice> out;
  double out_score = std::numeric_limits<double>::infinity();
  for (std::size_t gi = 0; gi < best.size(); ++gi) {
    const Best& b = best[gi];
    if (!std::isfinite(b.cost)) continue;
    const mapping::FrontierGroup& group = frontiers.groups[gi];
    if (filter_ahead && (group.mean_W - p_vehicle_W).dot(fwd) < options_.min_ahead_m) continue;
    bool same = false;
    if (previous_) {
      const double r2 = options_.hysteresis_radius_m * options_.hysteresis_radius_m;
      for (const auto& c : group.cells) {
        if ((grid.cellCenter(c) - *previous_).squaredNorm() <= r2) {
          same = true;
          break;
        }
      }
    }
    const double score = b.cost - (same ? options_.switch_margin_m : 0.0);
    if (score < out_score) {
      out_score = score;
      out = FrontierChoice{static_cast<std::int32_t>(gi), b.cell, b.cost, b.path, same};
    }
  }
  if (out) previous_ = out->target_W;
  return out;
}

}  // namespace aerobat::planning
