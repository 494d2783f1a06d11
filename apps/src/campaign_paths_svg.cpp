#include "aerobat/apps/campaign_paths_svg.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "aerobat/apps/json_text.hpp"
#include "aerobat/apps/svg_map.hpp"
#include "aerobat/apps/text_escape.hpp"

namespace aerobat::apps {
namespace {

constexpr const char* kReached = "#1f4e9c";
constexpr const char* kCollided = "#d62728";
constexpr const char* kOther = "#9a9a9a";
constexpr double kMinStepM = 0.05;  ///< thinning of a path: points at least this far apart

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(field);
  return out;
}

/// The time of the first collision event in events.jsonl (nullopt: none, or no file).
std::optional<double> collisionTime(const std::filesystem::path& events) {
  std::ifstream in(events);
  for (std::string line; std::getline(in, line);) {
    const Json e = Json::parse(line, nullptr, false);  // a torn last line is skipped
    if (e.is_object() && e.value("kind", "") == "collision" && e.contains("t_s") && e.at("t_s").is_number()) {
      return e.at("t_s").get<double>();
    }
  }
  return std::nullopt;
}

std::string outcomeClass(const std::string& outcome) {
  return outcome == "reached" || outcome == "collided" ? outcome : "other";
}

}  // namespace

const char* campaignPathColor(const std::string& outcome) {
  if (outcome == "reached") return kReached;
  if (outcome == "collided") return kCollided;
  return kOther;
}

CampaignRunPath readCampaignRunPath(const std::filesystem::path& run_dir, unsigned long seed,
                                    const std::string& outcome) {
  CampaignRunPath run;
  run.seed = seed;
  run.outcome = outcome;
  std::ifstream in(run_dir / "trajectory.csv");
  std::string line;
  if (!std::getline(in, line)) return run;
  const auto header = splitCsv(line);
  const auto column = [&header](const char* name) -> std::size_t {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t it = column("t"), ix = column("true_x"), iy = column("true_y");
  if (ix >= header.size() || iy >= header.size()) return run;
  const std::optional<double> t_hit =
      outcome == "collided" ? collisionTime(run_dir / "events.jsonl") : std::nullopt;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  bool have_last = false, pending = false;
  while (std::getline(in, line)) {
    const auto f = splitCsv(line);
    if (f.size() <= std::max(ix, iy)) continue;  // a torn last row
    const Eigen::Vector2d p(std::strtod(f[ix].c_str(), nullptr), std::strtod(f[iy].c_str(), nullptr));
    const double t = it < f.size() ? std::strtod(f[it].c_str(), nullptr) : 0.0;
    if (t_hit && t <= *t_hit + 1e-9) run.collision = p;
    if (run.flown.empty() || (p - run.flown.back()).norm() >= kMinStepM) {
      run.flown.push_back(p);
      pending = false;
    } else {
      pending = true;
    }
    last = p;
    have_last = true;
  }
  if (pending) run.flown.push_back(last);
  if (outcome == "collided" && !run.collision && have_last) run.collision = last;
  return run;
}

std::string renderCampaignPathsSvg(const CampaignPathsPicture& d) {
  const double top = std::max(70.0, 44.0 + 14.0 * static_cast<double>(d.notes.size() + 1));
  const SvgMapPanel f(d.walls, 20, top, 1000.0, 700.0);
  const double width = 20 + f.width() + 20, height = top + f.height() + 24;
  long reached = 0, collided = 0, other = 0;
  for (const auto& r : d.runs)
    (r.outcome == "reached" ? reached : r.outcome == "collided" ? collided : other) += 1;

  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << svgNumber(width, 0) << "\" height=\""
     << svgNumber(height, 0) << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"20\" y=\"26\" font-size=\"18\" font-weight=\"bold\">" << escapeXml(d.title) << "</text>\n";
  std::vector<std::string> notes = d.notes;
  notes.push_back(std::to_string(d.runs.size()) + " runs: " + std::to_string(reached) + " reached (blue), " +
                  std::to_string(collided) + " collided (red, × where), " + std::to_string(other) +
                  " other (grey: timeout, aborted, no result)");
  for (std::size_t i = 0; i < notes.size(); ++i) {
    os << "<text x=\"20\" y=\"" << 44 + 14 * static_cast<int>(i) << "\" font-size=\"11\" fill=\"#333\">"
       << escapeXml(notes[i]) << "</text>\n";
  }
  f.drawBackground(os);
  f.drawGrid(os, d.walls, 2, "#3a3a3a");
  // Grey first, then blue, then red: the failures stay visible on top.
  for (const char* pass : {"other", "reached", "collided"}) {
    for (const auto& r : d.runs) {
      if (outcomeClass(r.outcome) != pass) continue;
      f.drawPolyline(os, r.flown, campaignPathColor(r.outcome), 1.6,
                     "class=\"path " + std::string(pass) + "\" data-seed=\"" + std::to_string(r.seed) +
                         "\" opacity=\"0.75\"");
    }
  }
  f.drawDot(os, d.start, 5, kReached);
  f.drawGoal(os, d.goal, d.goal_tolerance_m);
  for (const auto& r : d.runs) {
    if (!r.collision) continue;
    os << "<g class=\"collision\" data-seed=\"" << r.seed << "\">";
    f.drawCross(os, *r.collision, kCollided);
    os << "</g>\n";
  }
  f.drawScaleBar(os);
  os << "</svg>\n";
  return os.str();
}

}  // namespace aerobat::apps
