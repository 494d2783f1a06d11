#include "aerobat/planning/frontier_choice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerobat::planning {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// 8-connected Dijkstra from `start` over the cells `passable(col, row)` accepts (the start
/// cell itself always). `dist` gets metres per cell (infinity where not reached). `settled(i)`
/// is called once per cell index as its distance becomes final; returning true stops the
/// search there, leaving every distance settled so far exact (the rest are upper bounds or
/// infinity).
template <typename Passable, typename Settled>
void dijkstra(const mapping::OccupancyGrid2D& grid, const mapping::CellIndex& start, Passable passable,
              Settled settled, std::vector<float>& dist, std::vector<OpenCell>& open) {
  const int w = grid.width();
  const double res = grid.resolution();
  dist.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(grid.height()), kInf);
  const auto idx = [w](int col, int row) {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(col);
  };
  if (!grid.contains(start)) return;
  // A binary min-heap on a reused buffer (no allocation once it has grown).
  open.clear();
  const auto push = [&open](float d, std::size_t i) {
    open.push_back({d, static_cast<std::uint32_t>(i)});
    std::push_heap(open.begin(), open.end(), OpenCell::Later{});
  };
  dist[idx(start.col, start.row)] = 0.0F;
  push(0.0F, idx(start.col, start.row));
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const auto straight = static_cast<float>(res);
  const auto diag = static_cast<float>(res * std::sqrt(2.0));
  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end(), OpenCell::Later{});
    const float d = open.back().d;
    const std::size_t i = open.back().i;
    open.pop_back();
    if (d > dist[i]) continue;
    if (settled(i)) return;
    const int col = static_cast<int>(i % static_cast<std::size_t>(w));
    const int row = static_cast<int>(i / static_cast<std::size_t>(w));
    for (int k = 0; k < 8; ++k) {
      const int nc = col + kDc[k];
      const int nr = row + kDr[k];
      if (!grid.contains(nc, nr) || !passable(nc, nr)) continue;
      const float nd = d + (k < 4 ? straight : diag);
      const std::size_t j = idx(nc, nr);
      if (nd < dist[j]) {
        dist[j] = nd;
        push(nd, j);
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
  const auto clear = [&](int col, int row) { return field.cellValue(col, row) >= options_.clearance_m; };
  // D: from the vehicle over known free cells with clearance.
  dijkstra(grid, grid.worldToCell(p_vehicle_W),
           [&](int col, int row) { return grid.at(col, row) == mapping::CellState::kFree && clear(col, row); },
           [](std::size_t) { return false; }, dist_, open_);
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
  dijkstra(grid, grid.worldToCell(goal_W),
           [&](int col, int row) { return grid.at(col, row) != mapping::CellState::kOccupied && clear(col, row); },
           [&](std::size_t i) { return needed_[i] != 0 && --unsettled == 0; }, to_goal_, open_);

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
