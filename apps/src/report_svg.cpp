#include "aerobat/apps/report_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "aerobat/apps/text_escape.hpp"

namespace aerobat::apps {
namespace {

std::string fmt(double v, int prec = 2) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", prec, v);
  return buf;
}

/// World (m) to map-panel pixels, y flipped.
struct MapFrame {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1, scale = 10, left = 0, top = 0;
  [[nodiscard]] double px(double x) const { return left + (x - x0) * scale; }
  [[nodiscard]] double py(double y) const { return top + (y1 - y) * scale; }
};

/// Runs of equal cells per row, drawn as rectangles (far fewer elements than cells).
void drawGrid(std::ostringstream& os, const ReportGrid& g, const MapFrame& f, std::uint8_t value,
              const std::string& fill) {
  if (g.cells.empty()) return;
  os << "<g fill=\"" << fill << "\" stroke=\"none\" shape-rendering=\"crispEdges\">\n";
  for (int r = 0; r < g.height; ++r) {
    int c = 0;
    while (c < g.width) {
      if (g.cells[static_cast<std::size_t>(r) * g.width + c] != value) {
        ++c;
        continue;
      }
      const int c0 = c;
      while (c < g.width && g.cells[static_cast<std::size_t>(r) * g.width + c] == value) ++c;
      const double x = g.origin_x + c0 * g.resolution;
      const double y = g.origin_y + (r + 1) * g.resolution;
      os << "<rect x=\"" << fmt(f.px(x)) << "\" y=\"" << fmt(f.py(y)) << "\" width=\""
         << fmt((c - c0) * g.resolution * f.scale + 0.3) << "\" height=\"" << fmt(g.resolution * f.scale + 0.3)
         << "\"/>\n";
    }
  }
  os << "</g>\n";
}

void drawPolyline(std::ostringstream& os, const std::vector<Eigen::Vector2d>& pts, const MapFrame& f,
                  const std::string& stroke, double width, const std::string& extra = "") {
  if (pts.size() < 2) return;
  os << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << fmt(width) << "\" " << extra
     << " points=\"";
  for (const auto& p : pts) os << fmt(f.px(p.x()), 1) << "," << fmt(f.py(p.y()), 1) << " ";
  os << "\"/>\n";
}

void drawLegend(std::ostringstream& os, double x, double y) {
  const std::pair<const char*, const char*> items[] = {
      {"#1f4e9c", "flown (truth)"}, {"#d62728", "estimate"},        {"#ff9f1c", "planned trajectories"},
      {"#2ca02c", "smoothed RRT"},  {"#888888", "RRT path"},        {"#c000c0", "frontier cells"}};
  int i = 0;
  for (const auto& [color, label] : items) {
    const double yy = y + 16.0 * i++;
    os << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(yy) << "\" x2=\"" << fmt(x + 22) << "\" y2=\"" << fmt(yy)
       << "\" stroke=\"" << color << "\" stroke-width=\"3\"/>";
    os << "<text x=\"" << fmt(x + 28) << "\" y=\"" << fmt(yy + 4) << "\" font-size=\"11\">" << label << "</text>\n";
  }
}

/// Per-task histogram on a log10 µs axis with the deadline as a red line.
void drawTimings(std::ostringstream& os, const std::vector<TaskTiming>& tasks, double left, double top,
                 double width) {
  const double row_h = 54.0;
  const double lo = 0.0, hi = 6.0;  // 1 µs .. 1 s
  auto xOf = [&](double us) {
    const double l = std::clamp(std::log10(std::max(us, 1.0)), lo, hi);
    return left + 110 + (l - lo) / (hi - lo) * (width - 120);
  };
  os << "<text x=\"" << fmt(left) << "\" y=\"" << fmt(top - 8)
     << "\" font-size=\"13\" font-weight=\"bold\">Task execution time (log scale) vs deadline</text>\n";
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto& t = tasks[i];
    const double y0 = top + row_h * static_cast<double>(i);
    os << "<text x=\"" << fmt(left) << "\" y=\"" << fmt(y0 + 20) << "\" font-size=\"12\">" << escapeXml(t.name)
       << "</text>";
    os << "<text x=\"" << fmt(left) << "\" y=\"" << fmt(y0 + 34) << "\" font-size=\"9\" fill=\"#555\">misses "
       << t.misses << "/" << t.cycles << "</text>\n";
    os << "<rect x=\"" << fmt(left + 110) << "\" y=\"" << fmt(y0 + 4) << "\" width=\"" << fmt(width - 120)
       << "\" height=\"" << fmt(row_h - 14) << "\" fill=\"#f4f4f4\"/>\n";
    unsigned long long peak = 1;
    for (const auto& b : t.histogram) peak = std::max(peak, b.count);
    for (const auto& b : t.histogram) {
      const double xa = xOf(std::max(b.lo_us, 1.0)), xb = std::max(xOf(b.hi_us), xa + 1.0);
      const double h = (row_h - 16) * std::sqrt(static_cast<double>(b.count) / static_cast<double>(peak));
      os << "<rect x=\"" << fmt(xa) << "\" y=\"" << fmt(y0 + row_h - 10 - h) << "\" width=\"" << fmt(xb - xa)
         << "\" height=\"" << fmt(h) << "\" fill=\"#4c72b0\"/>";
    }
    const double xd = xOf(t.deadline_us);
    os << "<line x1=\"" << fmt(xd) << "\" y1=\"" << fmt(y0 + 2) << "\" x2=\"" << fmt(xd) << "\" y2=\""
       << fmt(y0 + row_h - 8) << "\" stroke=\"#d62728\" stroke-width=\"2\"/>";
    os << "<text x=\"" << fmt(xd + 3) << "\" y=\"" << fmt(y0 + 13) << "\" font-size=\"9\" fill=\"#d62728\">deadline "
       << fmt(t.deadline_us / 1000.0, 1) << " ms</text>";
    os << "<text x=\"" << fmt(left + 114) << "\" y=\"" << fmt(y0 + 13) << "\" font-size=\"9\" fill=\"#333\">p50 "
       << fmt(t.p50_us, 0) << " µs, p99 " << fmt(t.p99_us, 0) << " µs, max " << fmt(t.max_us, 0) << " µs</text>\n";
  }
  // Axis ticks.
  const double ya = top + row_h * static_cast<double>(tasks.size()) + 4;
  const char* labels[] = {"1µs", "10µs", "100µs", "1ms", "10ms", "100ms", "1s"};
  for (int e = 0; e <= 6; ++e) {
    const double x = xOf(std::pow(10.0, e));
    os << "<text x=\"" << fmt(x - 10) << "\" y=\"" << fmt(ya + 8) << "\" font-size=\"9\">" << labels[e] << "</text>";
  }
  os << "\n";
}

/// Position error over time and, when the estimator reports one, its 3 sigma bound.
void drawErrorPlot(std::ostringstream& os, const ReportData& d, double left, double top, double width,
                   double height) {
  const auto& err = d.position_error;
  const auto& sig = d.position_3sigma_m;
  os << "<text x=\"" << fmt(left) << "\" y=\"" << fmt(top - 8)
     << "\" font-size=\"13\" font-weight=\"bold\">Estimation position error (" << escapeXml(d.estimator)
     << ")</text>\n";
  os << "<rect x=\"" << fmt(left) << "\" y=\"" << fmt(top) << "\" width=\"" << fmt(width) << "\" height=\""
     << fmt(height) << "\" fill=\"#f4f4f4\"/>\n";
  if (err.empty()) {
    os << "<text x=\"" << fmt(left + 10) << "\" y=\"" << fmt(top + 20)
       << "\" font-size=\"11\" fill=\"#555\">estimator: truth (no error to show)</text>\n";
    return;
  }
  const bool with_sigma = sig.size() == err.size();
  const double t_max = std::max(err.back().first, 1e-3);
  double e_max = 0.05;
  for (const auto& p : err) e_max = std::max(e_max, p.second);
  if (with_sigma) {
    for (double v : sig) e_max = std::max(e_max, v);
  }
  const auto series = [&](auto value_at, const std::string& stroke, const std::string& extra) {
    os << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"1.5\" " << extra << " points=\"";
    for (std::size_t i = 0; i < err.size(); ++i) {
      const double v = value_at(i);
      os << fmt(left + err[i].first / t_max * width, 1) << "," << fmt(top + height - v / e_max * height, 1) << " ";
    }
    os << "\"/>\n";
  };
  if (with_sigma) series([&](std::size_t i) { return sig[i]; }, "#555555", "stroke-dasharray=\"5 3\"");
  series([&](std::size_t i) { return err[i].second; }, "#d62728", "");
  os << "<text x=\"" << fmt(left + 4) << "\" y=\"" << fmt(top + 12) << "\" font-size=\"9\">" << fmt(e_max, 2)
     << " m</text><text x=\"" << fmt(left + width - 40) << "\" y=\"" << fmt(top + height + 12)
     << "\" font-size=\"9\">" << fmt(t_max, 1) << " s</text>\n";
  os << "<text x=\"" << fmt(left + width - 230) << "\" y=\"" << fmt(top + 12)
     << "\" font-size=\"9\"><tspan fill=\"#d62728\">|position error|</tspan>"
     << (with_sigma ? "  <tspan fill=\"#555555\">- - 3 sqrt(trace P_pos)</tspan>" : "  (no covariance)") << "</text>\n";
}

/// Σσ of each camera frame's tracked features over time (thesis Fig. 5.12).
void drawVisibilityPlot(std::ostringstream& os, const ReportData& d, double left, double top, double width,
                        double height) {
  const auto& v = d.visibility;
  os << "<text x=\"" << fmt(left) << "\" y=\"" << fmt(top - 8)
     << "\" font-size=\"13\" font-weight=\"bold\">Visibility of the tracked features (sum of sigma per frame)</text>\n";
  os << "<rect x=\"" << fmt(left) << "\" y=\"" << fmt(top) << "\" width=\"" << fmt(width) << "\" height=\""
     << fmt(height) << "\" fill=\"#f4f4f4\"/>\n";
  const double t_max = std::max(v.back().first, 1e-3);
  double v_max = 1.0;
  for (const auto& p : v) v_max = std::max(v_max, p.second);
  os << "<polyline fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"1.5\" points=\"";
  for (const auto& p : v) {
    os << fmt(left + p.first / t_max * width, 1) << "," << fmt(top + height - p.second / v_max * height, 1) << " ";
  }
  os << "\"/>\n<text x=\"" << fmt(left + 4) << "\" y=\"" << fmt(top + 12) << "\" font-size=\"9\">" << fmt(v_max, 1)
     << "</text><text x=\"" << fmt(left + width - 40) << "\" y=\"" << fmt(top + height + 12) << "\" font-size=\"9\">"
     << fmt(t_max, 1) << " s</text>\n";
}

}  // namespace

std::string renderReportSvg(const ReportData& d) {
  MapFrame f;
  const auto& g = d.true_walls;
  f.x0 = g.origin_x;
  f.y0 = g.origin_y;
  f.x1 = g.origin_x + g.width * g.resolution;
  f.y1 = g.origin_y + g.height * g.resolution;
  const double map_w_m = std::max(f.x1 - f.x0, 1.0), map_h_m = std::max(f.y1 - f.y0, 1.0);
  f.scale = std::min(760.0 / map_w_m, 620.0 / map_h_m);
  f.left = 20;
  f.top = std::max(70.0, 44.0 + 14.0 * static_cast<double>(d.notes.size()));
  const double map_w = map_w_m * f.scale, map_h = map_h_m * f.scale;
  const double side_left = f.left + map_w + 30, side_w = 520;
  const double timings_h = 54.0 * static_cast<double>(d.tasks.size()) + 40;
  const double width = side_left + side_w + 20;
  const double error_top = f.top + 130 + timings_h + 30, error_h = 110;
  const double vis_top = error_top + error_h + 40, vis_h = d.visibility.empty() ? 0.0 : 110.0;
  const double height = std::max(f.top + map_h + 30, (d.visibility.empty() ? error_top + error_h : vis_top + vis_h) + 24);

  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(width, 0) << "\" height=\"" << fmt(height, 0)
     << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"20\" y=\"26\" font-size=\"18\" font-weight=\"bold\">" << escapeXml(d.title) << "</text>\n";
  for (std::size_t i = 0; i < d.notes.size(); ++i) {
    os << "<text x=\"20\" y=\"" << 44 + 14 * static_cast<int>(i) << "\" font-size=\"11\" fill=\"#333\">"
       << escapeXml(d.notes[i]) << "</text>\n";
  }
  os << "<rect x=\"" << fmt(f.left) << "\" y=\"" << fmt(f.top) << "\" width=\"" << fmt(map_w) << "\" height=\""
     << fmt(map_h) << "\" fill=\"#fbfbf7\" stroke=\"#999\"/>\n";
  // True walls first: observed occupied cells lie on them and must stay visible.
  drawGrid(os, d.true_walls, f, 2, "#3a3a3a");
  drawGrid(os, d.observed, f, 1, "#dcefd9");
  drawGrid(os, d.observed, f, 2, "#e39a6b");
  if (!d.frontier_cells.empty()) {
    os << "<g fill=\"#c000c0\">";
    for (const auto& p : d.frontier_cells) {
      os << "<circle cx=\"" << fmt(f.px(p.x()), 1) << "\" cy=\"" << fmt(f.py(p.y()), 1) << "\" r=\"1.5\"/>";
    }
    os << "</g>\n";
  }
  for (const auto& p : d.rrt_paths) drawPolyline(os, p, f, "#888888", 1.0, "stroke-dasharray=\"4 3\"");
  for (const auto& p : d.smoothed_paths) drawPolyline(os, p, f, "#2ca02c", 1.2, "opacity=\"0.7\"");
  for (const auto& p : d.planned) drawPolyline(os, p, f, "#ff9f1c", 1.2, "opacity=\"0.8\"");
  drawPolyline(os, d.estimated, f, "#d62728", 1.5);
  drawPolyline(os, d.flown, f, "#1f4e9c", 2.5);
  os << "<circle cx=\"" << fmt(f.px(d.start.x())) << "\" cy=\"" << fmt(f.py(d.start.y()))
     << "\" r=\"5\" fill=\"#1f4e9c\"/>\n";
  os << "<circle cx=\"" << fmt(f.px(d.goal.x())) << "\" cy=\"" << fmt(f.py(d.goal.y())) << "\" r=\""
     << fmt(std::max(d.goal_tolerance_m * f.scale, 4.0)) << "\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"2.5\"/>\n";
  for (const auto& c : d.collisions) {
    os << "<text x=\"" << fmt(f.px(c.x()) - 6) << "\" y=\"" << fmt(f.py(c.y()) + 6)
       << "\" font-size=\"18\" fill=\"#d62728\" font-weight=\"bold\">×</text>\n";
  }
  // Scale bar: 5 m.
  const double sb = 5.0 * f.scale;
  os << "<line x1=\"" << fmt(f.left + 10) << "\" y1=\"" << fmt(f.top + map_h - 12) << "\" x2=\"" << fmt(f.left + 10 + sb)
     << "\" y2=\"" << fmt(f.top + map_h - 12) << "\" stroke=\"black\" stroke-width=\"3\"/><text x=\""
     << fmt(f.left + 12) << "\" y=\"" << fmt(f.top + map_h - 18) << "\" font-size=\"10\">5 m</text>\n";
  drawLegend(os, side_left, f.top + 4);
  drawTimings(os, d.tasks, side_left, f.top + 130, side_w);
  drawErrorPlot(os, d, side_left, error_top, side_w, error_h);
  if (!d.visibility.empty()) drawVisibilityPlot(os, d, side_left, vis_top, side_w, vis_h);
  os << "</svg>\n";
  return os.str();
}

}  // namespace aerobat::apps
