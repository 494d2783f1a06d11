#include "aerobat/worlds/world_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "aerobat/core/config.hpp"
#include "aerobat/core/random.hpp"
#include "route_draft.hpp"
#include "world_raster.hpp"

namespace aerobat::worlds {
namespace {

using detail::AttachKind;
using detail::RouteDraft;

constexpr double kDeg = M_PI / 180.0;
constexpr double kStartBack_m = 2.5;  ///< corridor behind the start

Eigen::Vector2d dir(double heading) { return {std::cos(heading), std::sin(heading)}; }
Eigen::Vector2d leftOf(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

/// The draft turned into geometry: vertices, the centre line and the shapes.
struct Layout {
  std::vector<Eigen::Vector2d> vertices;  ///< start, one per turn, goal
  std::vector<double> headings;           ///< per leg
  std::vector<PathPiece> path;
  std::vector<LayoutShape> shapes;
  double end_overrun_m = 0.0;
};

void addShape(Layout& l, const OrientedRect& r, std::vector<int> joins, bool fill = false) {
  l.shapes.push_back({r, fill, std::move(joins)});
}

/// Vertices (start, one per turn, goal), headings and the centre line of the draft.
void buildRoute(const RouteDraft& d, const std::vector<double>& tan_len, Layout& l) {
  const int n_legs = static_cast<int>(d.legs_.size());
  const double r = d.radius();
  double h = 0.0;
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  l.vertices.push_back(v);
  for (int k = 0; k < n_legs; ++k) {
    l.headings.push_back(h);
    const double len = (k > 0 ? tan_len[k - 1] : 0.0) + d.legs_[k].straight_m + (k + 1 < n_legs ? tan_len[k] : 0.0);
    v += len * dir(h);
    l.vertices.push_back(v);
    if (k + 1 < n_legs) h += d.turns_[k];
  }
  // Centre line: lines joined by arcs of radius r.
  Eigen::Vector2d p = l.vertices[0];
  for (std::size_t k = 0; k < d.turns_.size(); ++k) {
    const Eigen::Vector2d& vk = l.vertices[k + 1];
    const Eigen::Vector2d d_in = dir(l.headings[k]);
    const Eigen::Vector2d d_out = dir(l.headings[k + 1]);
    const Eigen::Vector2d t0 = vk - tan_len[k] * d_in;
    PathPiece line;
    line.a_W = p;
    line.b_W = t0;
    l.path.push_back(line);
    const double s = d.turns_[k] > 0 ? 1.0 : -1.0;
    PathPiece arc;
    arc.arc = true;
    arc.a_W = t0;
    arc.radius_m = r;
    arc.center_W = t0 + s * r * leftOf(d_in);
    const Eigen::Vector2d rel = t0 - arc.center_W;
    arc.start_angle_rad = std::atan2(rel.y(), rel.x());
    arc.sweep_rad = d.turns_[k];
    l.path.push_back(arc);
    p = vk + tan_len[k] * d_out;
  }
  PathPiece last;
  last.a_W = p;
  last.b_W = l.vertices.back();
  l.path.push_back(last);

}

/// The legs' rectangles (shape k is leg k).
void addLegShapes(const RouteDraft& d, double end_overrun_m, Layout& l) {
  const int n_legs = static_cast<int>(d.legs_.size());
  // Corridor segments, joined to the legs up to two away (doglegs and S bends bring those
  // close). At a turn of θ each reaches (w/2) tan(θ/2) past the vertex: their union is the
  // mitred corner, with no nub of rock or pocket of space; past 90° the reach stays w/2 and the
  // outer corner is cut off square (a mitre would be a long spike).
  auto reach = [&](int turn, double w) { return 0.5 * w * std::min(1.0, std::tan(0.5 * std::abs(d.turns_[static_cast<std::size_t>(turn)]))); };
  for (int k = 0; k < n_legs; ++k) {
    const double w = d.legs_[k].width_m;
    const double back = k == 0 ? std::max(kStartBack_m, d.start_back_m_) : reach(k - 1, w);
    const double ahead = k + 1 == n_legs ? end_overrun_m : reach(k, w);
    std::vector<int> joins;
    for (int j = std::max(0, k - 2); j <= std::min(n_legs - 1, k + 2); ++j) {
      if (j != k) joins.push_back(j);
    }
    addShape(l, OrientedRect::between(l.vertices[k], l.vertices[k + 1], w, back, ahead), joins);
  }
  l.end_overrun_m = end_overrun_m;
}

/// Branches, overruns, T arms, chords, bumps, rooms and pillars.
void addAttachmentShapes(const RouteDraft& d, const std::vector<double>& tan_len, Layout& l) {
  for (const auto& at : d.attachments_) {
    switch (at.kind) {
      case AttachKind::kBranch: {
        const int k = at.index;
        const double before = k > 0 ? tan_len[k - 1] : 0.0;
        const Eigen::Vector2d mouth = l.vertices[k] + (before + 0.5 * d.legs_[k].straight_m) * dir(l.headings[k]);
        const Eigen::Vector2d bd = dir(l.headings[k] + at.angle_rad);
        addShape(l, OrientedRect::between(mouth, mouth + (d.legs_[k].width_m / 2 + at.length_m) * bd, at.width_m, 0, 0),
                 {k});
        break;
      }
      case AttachKind::kOverrun: {
        const int t = at.index;
        const Eigen::Vector2d& vt = l.vertices[t + 1];
        const double w = d.legs_[t].width_m;
        addShape(l, OrientedRect::between(vt, vt + (w / 2 + at.length_m) * dir(l.headings[t]), w, 0, 0), {t, t + 1});
        break;
      }
      case AttachKind::kTArm: {
        const int t = at.index;
        const Eigen::Vector2d& vt = l.vertices[t + 1];
        const double w = d.legs_[t + 1].width_m;
        const double reach = d.legs_[t].width_m / 2 + at.length_m;
        addShape(l, OrientedRect::between(vt, vt - reach * dir(l.headings[t + 1]), w, 0, 0), {t, t + 1});
        break;
      }
      case AttachKind::kChord: {
        const int t = at.index;
        addShape(l, OrientedRect::between(l.vertices[t + 1], l.vertices[t + 4], d.legs_[t].width_m, 0, 0),
                 {t, t + 1, t + 3, t + 4});
        break;
      }
      case AttachKind::kBump: {
        const int k = at.index;
        const Eigen::Vector2d dk = dir(l.headings[k]);
        const Eigen::Vector2d n = (at.angle_rad > 0 ? 1.0 : -1.0) * leftOf(dk);
        const Eigen::Vector2d p1 = l.vertices[k] + at.along_m * dk;
        const Eigen::Vector2d p2 = p1 + at.length_m * dk;
        const double wb = at.width_m;
        const int arm1 = static_cast<int>(l.shapes.size());
        addShape(l, OrientedRect::between(p1, p1 + at.offset_m * n, wb, 0, wb / 2), {k, arm1 + 1});
        addShape(l, OrientedRect::between(p1 + at.offset_m * n, p2 + at.offset_m * n, wb, wb / 2, wb / 2),
                 {arm1, arm1 + 2});
        addShape(l, OrientedRect::between(p2, p2 + at.offset_m * n, wb, 0, wb / 2), {k, arm1 + 1});
        break;
      }
      case AttachKind::kRoom: {
        const int t = at.index;
        const Eigen::Vector2d& vt = l.vertices[t + 1];
        const Eigen::Vector2d ex = dir(l.headings[t]);
        const Eigen::Vector2d ey = (d.turns_[t] > 0 ? 1.0 : -1.0) * leftOf(ex);  // towards the exit
        OrientedRect room;
        room.axis_W = ex;
        room.center_W = vt + 0.5 * (at.ahead_m - at.back_m) * ex + 0.5 * (at.exit_side_m - at.other_side_m) * ey;
        room.half_length_m = 0.5 * (at.ahead_m + at.back_m);
        room.half_width_m = 0.5 * (at.exit_side_m + at.other_side_m);
        const int room_index = static_cast<int>(l.shapes.size());
        addShape(l, room, {t, t + 1});
        for (const auto& pl : at.pillars) {
          OrientedRect pr;
          pr.axis_W = ex;
          pr.center_W = vt + pl.x() * ex + pl.y() * ey;
          pr.half_length_m = pr.half_width_m = pl.z();
          addShape(l, pr, {room_index}, true);
        }
        break;
      }
    }
  }
}

Layout buildLayout(const RouteDraft& d, double end_overrun_m) {
  Layout l;
  std::vector<double> tan_len(d.turns_.size());
  for (std::size_t k = 0; k < d.turns_.size(); ++k) tan_len[k] = d.tangentLength(d.turns_[k]);
  buildRoute(d, tan_len, l);
  addLegShapes(d, end_overrun_m, l);
  addAttachmentShapes(d, tan_len, l);
  return l;
}

/// Do parts that should not touch keep a wall of at least `wall_m` between them?
bool wallsHold(const Layout& l, double wall_m) {
  const int n = static_cast<int>(l.shapes.size());
  for (int i = 0; i < n; ++i) {
    if (l.shapes[i].fill) continue;
    for (int j = i + 1; j < n; ++j) {
      if (l.shapes[j].fill) continue;
      const auto& ji = l.shapes[i].joins;
      const auto& jj = l.shapes[j].joins;
      if (std::find(ji.begin(), ji.end(), j) != ji.end() || std::find(jj.begin(), jj.end(), i) != jj.end()) continue;
      if (rectDistance(l.shapes[i].rect, l.shapes[j].rect) < wall_m) return false;
    }
  }
  return true;
}

/// Drop pillars (other than the first of a room) that come closer to the route than the
/// clearance allows; the first one moves on along the line until it is clear (or is dropped).
double pathDistance(const std::vector<PathSample>& samples, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : samples) best = std::min(best, (s.p_W - p).norm());
  return best;
}

void clearPillars(Layout& l, double clearance_m) {
  const auto samples = samplePath(l.path, 0.1);
  std::vector<LayoutShape> kept;
  std::vector<int> remap(l.shapes.size(), -1);
  for (std::size_t i = 0; i < l.shapes.size(); ++i) {
    const auto& s = l.shapes[i];
    if (s.fill) {
      const double half_diag = s.rect.half_length_m * std::sqrt(2.0);
      if (pathDistance(samples, s.rect.center_W) < half_diag + clearance_m + 0.3) continue;
    }
    remap[i] = static_cast<int>(kept.size());
    kept.push_back(s);
  }
  for (auto& s : kept) {
    std::vector<int> joins;
    for (int j : s.joins) {
      if (j >= 0 && remap[static_cast<std::size_t>(j)] >= 0) joins.push_back(remap[static_cast<std::size_t>(j)]);
    }
    s.joins = std::move(joins);
  }
  l.shapes = std::move(kept);
}

std::vector<WorldClass> drawClasses(std::uint64_t seed, core::Rng& rng) {
  std::vector<WorldClass> classes;
  const auto primary = static_cast<WorldClass>(seed % kWorldClassCount);
  const int extra = rng.uniform() < 0.5 ? 1 : 2;
  for (int k = 0; k < extra; ++k) {
    classes.push_back(static_cast<WorldClass>(std::min<int>(kWorldClassCount - 1, static_cast<int>(rng.uniform() * kWorldClassCount))));
  }
  const auto at = static_cast<std::size_t>(std::min<double>(static_cast<double>(classes.size()), rng.uniform() * (classes.size() + 1)));
  classes.insert(classes.begin() + static_cast<std::ptrdiff_t>(at), primary);
  return classes;
}

void addAngleTags(const std::vector<double>& turns, std::vector<std::string>& tags) {
  for (double a : turns) {
    const double deg = std::abs(a) / kDeg;
    tags.emplace_back(deg < 60.0 ? "turn_30_60" : deg <= 105.0 ? "turn_60_105" : "turn_105_135");
  }
}

/// pillar_in_line when a room's first pillar survived clearPillars, room_exit_off_goal when
/// the goal lies more than 45° from a room's exit.
void addRoomTags(const RouteDraft& draft, const Layout& layout, std::vector<std::string>& tags) {
  bool pillar_kept = false;
  for (const auto& at : draft.attachments_) {
    if (at.kind != AttachKind::kRoom) continue;
    const auto& vt = layout.vertices[static_cast<std::size_t>(at.index) + 1];
    const Eigen::Vector2d ex = dir(layout.headings[static_cast<std::size_t>(at.index)]);
    const Eigen::Vector2d in_line = vt + at.pillars.front().x() * ex;
    for (const auto& s : layout.shapes) pillar_kept = pillar_kept || (s.fill && (s.rect.center_W - in_line).norm() < 1e-9);
    const Eigen::Vector2d exit_dir = dir(layout.headings[static_cast<std::size_t>(at.index) + 1]);
    const Eigen::Vector2d to_goal = (layout.vertices.back() - vt).normalized();
    if (exit_dir.dot(to_goal) < std::cos(45.0 * kDeg)) tags.emplace_back("room_exit_off_goal");
  }
  if (!pillar_kept) std::erase(tags, std::string("pillar_in_line"));
}

}  // namespace

const char* worldClassTag(WorldClass c) noexcept {
  switch (c) {
    case WorldClass::kTurn: return "turn";
    case WorldClass::kDogleg45: return "dogleg_45";
    case WorldClass::kWideS: return "wide_s";
    case WorldClass::kRoom: return "room";
    case WorldClass::kDeadEnd: return "dead_end";
    case WorldClass::kTJunction: return "t_junction";
    case WorldClass::kLoop: return "loop";
  }
  return "?";
}

GeneratedWorld generateWorld(std::uint64_t seed, const std::string& name, const GeneratorOptions& o) {
  core::Rng rng = core::Rng::stream(seed, "worlds");
  for (int attempt = 1; attempt <= o.max_attempts; ++attempt) {
    RouteDraft draft(rng, o);
    const auto primary = static_cast<WorldClass>(seed % kWorldClassCount);
    bool primary_done = false;
    for (const WorldClass c : drawClasses(seed, rng)) {
      const bool is_primary = c == primary && !primary_done;
      primary_done = primary_done || is_primary;
      draft.addClass(c, is_primary ? static_cast<int>(seed / kWorldClassCount) : -1);
    }
    draft.straight(rng.uniform(4.0, 8.0));
    const double end_overrun = rng.uniform(1.5, 4.0);
    Layout layout = buildLayout(draft, end_overrun);
    if (!wallsHold(layout, o.wall_min_m)) continue;
    clearPillars(layout, o.required_clearance_m);
    RasterResult raster = rasterise(layout.shapes, layout.path, o);
    if (!(raster.min_clearance_m >= o.required_clearance_m)) continue;

    GeneratedWorld w;
    w.name = name;
    w.seed = seed;
    w.attempts = attempt;
    w.tags = draft.tags_;
    addAngleTags(draft.turns_, w.tags);
    addRoomTags(draft, layout, w.tags);
    for (const auto& leg : draft.legs_) {
      if (leg.width_m <= 3.0) w.tags.emplace_back("narrow");
    }
    if (end_overrun < 2.5) w.tags.emplace_back("goal_near_wall");
    std::sort(w.tags.begin(), w.tags.end());
    w.tags.erase(std::unique(w.tags.begin(), w.tags.end()), w.tags.end());

    const Eigen::Vector2d shift = raster.shift_W;
    for (auto& s : layout.shapes) s.rect.center_W += shift;
    for (auto& p : layout.path) {
      p.a_W += shift;
      p.b_W += shift;
      p.center_W += shift;
    }
    w.shapes = std::move(layout.shapes);
    w.path = std::move(layout.path);
    w.path_length_m = 0.0;
    w.min_path_radius_m = std::numeric_limits<double>::infinity();
    for (const auto& p : w.path) {
      w.path_length_m += p.length();
      if (p.arc) w.min_path_radius_m = std::min(w.min_path_radius_m, p.radius_m);
    }
    w.min_clearance_m = raster.min_clearance_m;
    w.min_width_m = std::numeric_limits<double>::infinity();
    w.max_width_m = 0.0;
    for (const auto& leg : draft.legs_) {
      w.min_width_m = std::min(w.min_width_m, leg.width_m);
      w.max_width_m = std::max(w.max_width_m, leg.width_m);
    }
    w.turn_angles_rad = draft.turns_;
    const Eigen::Vector2d s0 = layout.vertices.front() + shift;
    const Eigen::Vector2d g = layout.vertices.back() + shift;
    w.start_W = Eigen::Vector3d(s0.x(), s0.y(), o.flight_height_m);
    w.start_yaw_rad = 0.0;
    w.goal_W = Eigen::Vector3d(g.x(), g.y(), o.flight_height_m);
    std::ostringstream desc;
    for (std::size_t k = 0; k < draft.notes_.size(); ++k) desc << (k ? "; " : "") << draft.notes_[k];
    w.description = desc.str();
    w.width_cells = raster.width;
    w.height_cells = raster.height;
    w.resolution_m = o.resolution_m;
    w.wall_height_m = o.wall_height_m;
    w.occupied = std::move(raster.occupied);
    return w;
  }
  std::ostringstream os;
  os << "world seed " << seed << ": no layout passed the wall and clearance checks in " << o.max_attempts
     << " attempts";
  throw core::ConfigError(os.str());
}

}  // namespace aerobat::worlds
