// World::loadFile / World::fromConfig: ROS map_server YAML + PGM (DESIGN.md §3).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "aerobat/sim/pgm.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::sim {
namespace {

using core::ConfigNode;

const std::vector<std::string> kWorldKeys = {"image",       "resolution", "origin",      "negate",
                                             "occupied_thresh", "free_thresh", "mode",  "wall_height",
                                             "landmarks",   "description", "wall_texture"};

void rejectUnknownWorldKeys(const ConfigNode& cfg) {
  for (const auto& kv : cfg.yaml()) {
    const auto key = cfg.keyName(kv.first);
    if (std::find(kWorldKeys.begin(), kWorldKeys.end(), key) == kWorldKeys.end()) {
      cfg.fail(key, "unknown key (allowed here: " + core::joinWords(kWorldKeys) + ")");
    }
  }
}

double requireNumber(const ConfigNode& cfg, const std::string& key, double lo, double hi, const std::string& what) {
  if (!cfg.has(key)) cfg.fail(key, "missing required key (" + what + ")");
  return cfg.getNumber(key, 0.0, lo, hi);
}

bool readNegate(const ConfigNode& cfg) {
  const std::string v = cfg.get<std::string>("negate", "0");
  if (v == "0" || v == "false") return false;
  if (v == "1" || v == "true") return true;
  cfg.fail("negate", "'" + v + "' is not allowed (allowed: 0, 1)");
}

std::vector<Eigen::Vector3d> readLandmarks(const ConfigNode& cfg, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                           double wall_height) {
  std::vector<Eigen::Vector3d> out;
  if (!cfg.has("landmarks")) return out;
  const YAML::Node list = cfg.yaml()["landmarks"];
  if (!list.IsSequence()) cfg.fail("landmarks", "expected a list of [x, y, z] points");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string entry = "entry " + std::to_string(i);
    const YAML::Node p = list[i];
    if (!p.IsSequence() || p.size() != 3) cfg.fail("landmarks", entry + ": expected [x, y, z]");
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) {
      try {
        v[k] = p[k].as<double>();
      } catch (const YAML::Exception&) {
        cfg.fail("landmarks", entry + ": '" + p[k].Scalar() + "' is not a number");
      }
    }
    if (!v.allFinite() || v.x() < lo.x() || v.x() > hi.x() || v.y() < lo.y() || v.y() > hi.y() || v.z() < 0.0 ||
        v.z() > wall_height) {
      std::ostringstream os;
      os << entry << ": [" << v.x() << ", " << v.y() << ", " << v.z() << "] lies outside the world (x " << lo.x()
         << " to " << hi.x() << ", y " << lo.y() << " to " << hi.y() << ", z 0 to " << wall_height << ")";
      cfg.fail("landmarks", os.str());
    }
    out.push_back(v);
  }
  return out;
}

/// `wall_texture`, with its explicit patches checked against the world's box.
WallTextureOptions readWallTexture(const ConfigNode& cfg, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                   double wall_height) {
  const ConfigNode node = cfg.child("wall_texture");
  WallTextureOptions t = WallTextureOptions::fromConfig(node);
  for (std::size_t i = 0; i < t.patches.size(); ++i) {
    const Eigen::Vector3d& c = t.patches[i].center_W;
    if (c.x() < lo.x() || c.x() > hi.x() || c.y() < lo.y() || c.y() > hi.y() || c.z() < 0.0 || c.z() > wall_height) {
      std::ostringstream os;
      os << "entry " << i << ": centre [" << c.x() << ", " << c.y() << ", " << c.z() << "] lies outside the world (x "
         << lo.x() << " to " << hi.x() << ", y " << lo.y() << " to " << hi.y() << ", z 0 to " << wall_height << ")";
      node.fail("patches", os.str());
    }
  }
  return t;
}

}  // namespace

World World::loadFile(const std::filesystem::path& yaml_path) { return fromConfig(ConfigNode::loadFile(yaml_path)); }

World World::fromConfig(const ConfigNode& cfg) {
  rejectUnknownWorldKeys(cfg);
  if (!cfg.has("image")) cfg.fail("image", "missing required key (the PGM file, relative to this YAML)");
  const std::filesystem::path image_path = cfg.getPath("image", "");
  const double res = requireNumber(cfg, "resolution", 1e-4, 100.0, "metres per pixel, e.g. 0.1");
  if (!(res > 0.0)) cfg.fail("resolution", "must be positive (metres per pixel)");
  if (!cfg.has("origin")) cfg.fail("origin", "missing required key ([x, y, yaw] of the lower-left pixel)");
  const std::vector<double> origin = cfg.getNumbers("origin", {}, 3);
  if (!std::isfinite(origin[0]) || !std::isfinite(origin[1])) cfg.fail("origin", "must be finite");
  if (origin[2] != 0.0) cfg.fail("origin", "rotated maps (yaw != 0) are not supported");
  const bool negate = readNegate(cfg);
  const double occ_th = cfg.getNumber("occupied_thresh", 0.65, 0.0, 1.0);
  const double free_th = cfg.getNumber("free_thresh", 0.196, 0.0, 1.0);
  if (!(free_th < occ_th)) cfg.fail("free_thresh", "must be below occupied_thresh");
  (void)cfg.getEnum("mode", "trinary", {"trinary", "scale"});  // both threshold the same way here
  const double wall_height = requireNumber(cfg, "wall_height", 0.1, 100.0, "metres from floor to ceiling");
  (void)cfg.get<std::string>("description", "");

  std::error_code ec;  // a name the OS refuses (too long, a symlink loop) is not found either
  if (!std::filesystem::is_regular_file(image_path, ec)) {
    cfg.fail("image", "image file '" + image_path.string() + "' not found");
  }
  PgmImage img;
  try {
    img = readPgm(image_path);
  } catch (const core::ConfigError& e) {
    cfg.fail("image", e.what());
  }

  // map_server: row 0 of the picture is the top (largest y); the grid's row 0 is the bottom.
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  const double maxval = img.maxval;
  for (int row = 0; row < img.height; ++row) {
    const int iy = img.height - 1 - row;
    for (int ix = 0; ix < img.width; ++ix) {
      const double v = img.at(row, ix);
      const double p = negate ? v / maxval : (maxval - v) / maxval;
      const bool is_free = p < free_th && !(p > occ_th);
      occ[static_cast<std::size_t>(iy) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(ix)] =
          is_free ? 0 : 1;  // occupied and unknown
    }
  }
  const Eigen::Vector2d origin_W(origin[0], origin[1]);
  const Eigen::Vector2d hi = origin_W + res * Eigen::Vector2d(static_cast<double>(img.width), static_cast<double>(img.height));
  auto landmarks = readLandmarks(cfg, origin_W, hi, wall_height);
  WallTextureOptions texture = readWallTexture(cfg, origin_W, hi, wall_height);
  try {
    World w = fromOccupancy(img.width, img.height, res, origin_W, std::move(occ), wall_height, std::move(landmarks),
                            cfg.file());
    w.wall_texture_ = std::move(texture);
    return w;
  } catch (const core::ConfigError& e) {
    cfg.fail("image", e.what());
  }
}

}  // namespace aerobat::sim
