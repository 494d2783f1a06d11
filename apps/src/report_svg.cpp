#include "aerobat/apps/report_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "aerobat/apps/svg_map.hpp"
#include "aerobat/apps/text_escape.hpp"

namespace aerobat::apps {
namespace {

std::string fmt(double v, int prec = 2) { return svgNumber(v, prec); }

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
  const double top = std::max(70.0, 44.0 + 14.0 * static_cast<double>(d.notes.size()));
  const SvgMapPanel f(d.true_walls, 20, top, 760.0, 620.0);
  const double map_w = f.width(), map_h = f.height();
  const double side_left = 20 + map_w + 30, side_w = 520;
  const double timings_h = 54.0 * static_cast<double>(d.tasks.size()) + 40;
  const double width = side_left + side_w + 20;
  const double error_top = top + 130 + timings_h + 30, error_h = 110;
  const double vis_top = error_top + error_h + 40, vis_h = d.visibility.empty() ? 0.0 : 110.0;
  const double height = std::max(top + map_h + 30, (d.visibility.empty() ? error_top + error_h : vis_top + vis_h) + 24);

  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(width, 0) << "\" height=\"" << fmt(height, 0)
     << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"20\" y=\"26\" font-size=\"18\" font-weight=\"bold\">" << escapeXml(d.title) << "</text>\n";
  for (std::size_t i = 0; i < d.notes.size(); ++i) {
    os << "<text x=\"20\" y=\"" << 44 + 14 * static_cast<int>(i) << "\" font-size=\"11\" fill=\"#333\">"
       << escapeXml(d.notes[i]) << "</text>\n";
  }
  f.drawBackground(os);
  // True walls first: observed occupied cells lie on them and must stay visible.
  f.drawGrid(os, d.true_walls, 2, "#3a3a3a");
  f.drawGrid(os, d.observed, 1, "#dcefd9");
  f.drawGrid(os, d.observed, 2, "#e39a6b");
  if (!d.frontier_cells.empty()) {
    os << "<g fill=\"#c000c0\">";
    for (const auto& p : d.frontier_cells) {
      os << "<circle cx=\"" << fmt(f.px(p.x()), 1) << "\" cy=\"" << fmt(f.py(p.y()), 1) << "\" r=\"1.5\"/>";
    }
    os << "</g>\n";
  }
  for (const auto& p : d.rrt_paths) f.drawPolyline(os, p, "#888888", 1.0, "stroke-dasharray=\"4 3\"");
  for (const auto& p : d.smoothed_paths) f.drawPolyline(os, p, "#2ca02c", 1.2, "opacity=\"0.7\"");
  for (const auto& p : d.planned) f.drawPolyline(os, p, "#ff9f1c", 1.2, "opacity=\"0.8\"");
  f.drawPolyline(os, d.estimated, "#d62728", 1.5);
  f.drawPolyline(os, d.flown, "#1f4e9c", 2.5);
  f.drawDot(os, d.start, 5, "#1f4e9c");
  f.drawGoal(os, d.goal, d.goal_tolerance_m);
  for (const auto& c : d.collisions) f.drawCross(os, c, "#d62728");
  f.drawScaleBar(os);
  drawLegend(os, side_left, top + 4);
  drawTimings(os, d.tasks, side_left, top + 130, side_w);
  drawErrorPlot(os, d, side_left, error_top, side_w, error_h);
  if (!d.visibility.empty()) drawVisibilityPlot(os, d, side_left, vis_top, side_w, vis_h);
  os << "</svg>\n";
  return os.str();
}

}  // namespace aerobat::apps
