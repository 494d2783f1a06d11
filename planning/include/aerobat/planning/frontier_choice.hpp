#pragma once
/// \file frontier_choice.hpp
/// Which frontier to fly to (planner.frontier_choice: cost), chosen deterministically.
///
/// The thesis' frontier methods take the frontier that the RRT to the goal happens to cross
/// (Algorithm 3). With unknown space free, every exit from the known pocket is an equally
/// plausible way to the goal for the RRT, and which one it crosses is a lottery from cycle to
/// cycle. In a hallway with a dead end past a corner the vehicle then flips between "straight
/// on" and "turn" every planning cycle and commits when it is too late to turn (traced in
/// docs/mapping.md, frontier choice by cost).
///
/// This chooser scores every frontier group the vehicle can reach through known free space:
///   cost(G) = min over the group's reachable cells c of  D(c) + H(c),
/// D = the shortest 8-connected path from the vehicle's cell over known free cells with
/// clearance, H = the shortest path from c to the goal over every cell that is not a known
/// obstacle (unknown counts as free) — the frontier-exploration cost to a goal, with the walls
/// already seen in the way: a side branch whose straight line to the goal crosses the corridor
/// wall just flown along costs the way around that wall (where H has no way, e.g. a goal
/// outside the grid, the straight line is used). Two Dijkstra passes per cycle
/// (docs/benchmarks.md, frontier chooser). An 8-connected grid has two step lengths, so each
/// pass keeps one FIFO queue per step length instead of a heap: a cell's distances are
/// settled in non-decreasing order, so the entries appended to each queue are already sorted
/// and the least of the two heads is the heap's minimum (Dijkstra in O(cells), the same
/// distances bit for bit). Groups whose mean is not
/// ahead of the vehicle along its heading are skipped (a fixed-wing does not turn back into
/// the fan edges behind it).
/// Hysteresis: the group that holds the previous cycle's target (a cell within
/// `hysteresis_radius_m`) has `switch_margin_m` taken off its cost, so a choice is kept until
/// another one is clearly better. The planner then grows its RRT to the chosen cell, and the
/// horizon selectors take their crossing from that group.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "aerobat/mapping/distance_field.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/occupancy_grid.hpp"

namespace aerobat::planning {

/// One entry of the chooser's Dijkstra queues: a distance and a cell index.
struct OpenCell {
  float d;
  std::uint32_t i;
};

struct FrontierChoiceOptions {
  double clearance_m = 0.55;          ///< cells closer than this to an obstacle are not passable (the RRT's)
  double min_ahead_m = 1.0;           ///< group mean at least this far ahead along the heading
  double hysteresis_radius_m = 2.0;   ///< a group with a cell this close to the previous target is "the same"
  double switch_margin_m = 1.5;       ///< the same group's cost bonus, m
};

struct FrontierChoice {
  std::int32_t group = mapping::FrontierSet::kNoGroup;
  Eigen::Vector2d target_W = Eigen::Vector2d::Zero();  ///< the group's cell of least cost
  double cost_m = 0.0;                                 ///< its cost (before the hysteresis bonus)
  double path_m = 0.0;                                 ///< D at the target
  bool kept = false;                                   ///< the previous cycle's group was kept
};

class FrontierChooser {
 public:
  explicit FrontierChooser(const FrontierChoiceOptions& options = {}) : options_(options) {}

  /// Choose among `frontiers` (labels over `grid`'s cells). `field` is the obstacle field for
  /// the clearance test; `heading_W` the vehicle's direction of flight (unit or zero: no
  /// "ahead" filter). Nothing when no group is reachable and ahead, or when the goal itself
  /// is reachable through known free space (then the RRT goes straight to it).
  [[nodiscard]] std::optional<FrontierChoice> choose(const mapping::OccupancyGrid2D& grid,
                                                     const mapping::DistanceField2D& field,
                                                     const mapping::FrontierSet& frontiers,
                                                     const Eigen::Vector2d& p_vehicle_W,
                                                     const Eigen::Vector2d& heading_W,
                                                     const Eigen::Vector2d& goal_W);
  /// Forget the previous target (no hysteresis on the next call).
  void reset() noexcept { previous_.reset(); }
  [[nodiscard]] const FrontierChoiceOptions& options() const noexcept { return options_; }

 private:
  FrontierChoiceOptions options_;
  std::optional<Eigen::Vector2d> previous_;
  std::vector<float> dist_;     ///< scratch: D per cell
  std::vector<float> to_goal_;  ///< scratch: H per cell (exact at the frontier cells D reaches)
  std::vector<std::uint8_t> needed_;  ///< scratch: 1 at the frontier cells D reaches
  std::vector<std::uint8_t> passable_;  ///< scratch: per cell, kPassD | kPassH
  std::vector<OpenCell> open_straight_;  ///< scratch: the searches' FIFO of straight steps
  std::vector<OpenCell> open_diagonal_;  ///< scratch: the searches' FIFO of diagonal steps
};

}  // namespace aerobat::planning
