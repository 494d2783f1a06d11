#pragma once
/// \file svg_map.hpp
/// The top-down map panel shared by the SVG pictures (report.svg of a run, the flown paths of
/// a campaign setting): world metres to panel pixels with y up, the walls as grid runs, paths
/// as polylines, the start, the goal circle, collision marks and a 5 m scale bar.

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/apps/report_svg.hpp"

namespace aerobat::sim {
class World;
}

namespace aerobat::apps {

/// `v` with `prec` decimals, as SVG coordinates are written.
[[nodiscard]] std::string svgNumber(double v, int prec = 2);

/// The walls of `world` as a ReportGrid (cells == 2).
[[nodiscard]] ReportGrid wallGrid(const sim::World& world);

/// A map panel: the extent of a grid scaled to fit max_w × max_h pixels at (left, top).
class SvgMapPanel {
 public:
  SvgMapPanel(const ReportGrid& extent, double left, double top, double max_w, double max_h);

  [[nodiscard]] double px(double x) const { return left_ + (x - x0_) * scale_; }
  [[nodiscard]] double py(double y) const { return top_ + (y1_ - y) * scale_; }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] double width() const { return w_; }   ///< px
  [[nodiscard]] double height() const { return h_; }  ///< px

  /// The panel's background and border.
  void drawBackground(std::ostringstream& os) const;
  /// Runs of cells equal to `value` per row, as rectangles (far fewer elements than cells).
  void drawGrid(std::ostringstream& os, const ReportGrid& g, std::uint8_t value,
                const std::string& fill) const;
  void drawPolyline(std::ostringstream& os, const std::vector<Eigen::Vector2d>& pts,
                    const std::string& stroke, double width, const std::string& extra = "") const;
  /// A filled dot of radius r px.
  void drawDot(std::ostringstream& os, const Eigen::Vector2d& p, double r, const std::string& fill) const;
  /// The goal: a circle of the tolerance's radius (at least 4 px).
  void drawGoal(std::ostringstream& os, const Eigen::Vector2d& goal, double tolerance_m) const;
  /// A collision: a bold × centred on p.
  void drawCross(std::ostringstream& os, const Eigen::Vector2d& p, const std::string& fill) const;
  /// 5 m, at the panel's bottom left.
  void drawScaleBar(std::ostringstream& os) const;

 private:
  double x0_ = 0, y1_ = 1, scale_ = 10, left_ = 0, top_ = 0, w_ = 0, h_ = 0;
};

}  // namespace aerobat::apps
