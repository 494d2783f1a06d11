#include "aerobat/apps/svg_map.hpp"

#include <algorithm>
#include <cstdio>

#include "aerobat/sim/world.hpp"

namespace aerobat::apps {

std::string svgNumber(double v, int prec) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", prec, v);
  return buf;
}

ReportGrid wallGrid(const sim::World& w) {
  ReportGrid g;
  g.width = w.width();
  g.height = w.height();
  g.resolution = w.resolution();
  g.origin_x = w.origin().x();
  g.origin_y = w.origin().y();
  g.cells.resize(w.occupancy().size());
  for (std::size_t i = 0; i < w.occupancy().size(); ++i) g.cells[i] = w.occupancy()[i] ? 2 : 0;
  return g;
}

SvgMapPanel::SvgMapPanel(const ReportGrid& g, double left, double top, double max_w, double max_h)
    : x0_(g.origin_x), y1_(g.origin_y + g.height * g.resolution), left_(left), top_(top) {
  const double x1 = g.origin_x + g.width * g.resolution;
  const double map_w_m = std::max(x1 - x0_, 1.0), map_h_m = std::max(y1_ - g.origin_y, 1.0);
  scale_ = std::min(max_w / map_w_m, max_h / map_h_m);
  w_ = map_w_m * scale_;
  h_ = map_h_m * scale_;
}

void SvgMapPanel::drawBackground(std::ostringstream& os) const {
  os << "<rect x=\"" << svgNumber(left_) << "\" y=\"" << svgNumber(top_) << "\" width=\"" << svgNumber(w_)
     << "\" height=\"" << svgNumber(h_) << "\" fill=\"#fbfbf7\" stroke=\"#999\"/>\n";
}

void SvgMapPanel::drawGrid(std::ostringstream& os, const ReportGrid& g, std::uint8_t value,
                           const std::string& fill) const {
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
      os << "<rect x=\"" << svgNumber(px(x)) << "\" y=\"" << svgNumber(py(y)) << "\" width=\""
         << svgNumber((c - c0) * g.resolution * scale_ + 0.3) << "\" height=\""
         << svgNumber(g.resolution * scale_ + 0.3) << "\"/>\n";
    }
  }
  os << "</g>\n";
}

void SvgMapPanel::drawPolyline(std::ostringstream& os, const std::vector<Eigen::Vector2d>& pts,
                               const std::string& stroke, double width, const std::string& extra) const {
  if (pts.size() < 2) return;
  os << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << svgNumber(width) << "\" "
     << extra << " points=\"";
  for (const auto& p : pts) os << svgNumber(px(p.x()), 1) << "," << svgNumber(py(p.y()), 1) << " ";
  os << "\"/>\n";
}

void SvgMapPanel::drawDot(std::ostringstream& os, const Eigen::Vector2d& p, double r,
                          const std::string& fill) const {
  os << "<circle cx=\"" << svgNumber(px(p.x())) << "\" cy=\"" << svgNumber(py(p.y())) << "\" r=\""
     << svgNumber(r, 0) << "\" fill=\"" << fill << "\"/>\n";
}

void SvgMapPanel::drawGoal(std::ostringstream& os, const Eigen::Vector2d& goal, double tolerance_m) const {
  os << "<circle cx=\"" << svgNumber(px(goal.x())) << "\" cy=\"" << svgNumber(py(goal.y())) << "\" r=\""
     << svgNumber(std::max(tolerance_m * scale_, 4.0))
     << "\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"2.5\"/>\n";
}

void SvgMapPanel::drawCross(std::ostringstream& os, const Eigen::Vector2d& p, const std::string& fill) const {
  os << "<text x=\"" << svgNumber(px(p.x()) - 6) << "\" y=\"" << svgNumber(py(p.y()) + 6)
     << "\" font-size=\"18\" fill=\"" << fill << "\" font-weight=\"bold\">×</text>\n";
}

void SvgMapPanel::drawScaleBar(std::ostringstream& os) const {
  const double sb = 5.0 * scale_;
  os << "<line x1=\"" << svgNumber(left_ + 10) << "\" y1=\"" << svgNumber(top_ + h_ - 12) << "\" x2=\""
     << svgNumber(left_ + 10 + sb) << "\" y2=\"" << svgNumber(top_ + h_ - 12)
     << "\" stroke=\"black\" stroke-width=\"3\"/><text x=\"" << svgNumber(left_ + 12) << "\" y=\""
     << svgNumber(top_ + h_ - 18) << "\" font-size=\"10\">5 m</text>\n";
}

}  // namespace aerobat::apps
