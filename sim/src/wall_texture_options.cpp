#include "aerobat/sim/wall_texture_options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aerobat::sim {
namespace {

const std::vector<std::string> kKeys = {"patch_fraction", "patch_size_m", "seed", "patches"};
constexpr double kMaxPatchSizeM = 100.0;
constexpr long kMaxSeed = 0xFFFFFFFFL;

void rejectUnknown(const core::ConfigNode& node) {
  if (!node.yaml().IsMap()) return;
  for (const auto& kv : node.yaml()) {
    const auto key = node.keyName(kv.first);
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
      node.fail(key, "unknown key (allowed here: " + core::joinWords(kKeys) + ")");
    }
  }
}

std::vector<TexturePatch> readPatches(const core::ConfigNode& node, const YAML::Node& list) {
  if (!list.IsSequence()) node.fail("patches", "expected a list of [x, y, z, size] patches");
  std::vector<TexturePatch> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string entry = "entry " + std::to_string(i);
    const YAML::Node p = list[i];
    if (!p.IsSequence() || p.size() != 4) node.fail("patches", entry + ": expected [x, y, z, size]");
    double v[4] = {};
    for (std::size_t k = 0; k < 4; ++k) {
      try {
        v[k] = p[k].as<double>();
      } catch (const YAML::Exception&) {
        node.fail("patches", entry + ": '" + p[k].Scalar() + "' is not a number");
      }
      if (!std::isfinite(v[k])) node.fail("patches", entry + ": values must be finite");
    }
    if (!(v[3] > 0.0 && v[3] <= kMaxPatchSizeM)) {
      std::ostringstream os;
      os << entry << ": size " << v[3] << " is out of range (allowed: > 0 to " << kMaxPatchSizeM << " m)";
      node.fail("patches", os.str());
    }
    out.push_back({Eigen::Vector3d(v[0], v[1], v[2]), v[3]});
  }
  return out;
}

}  // namespace

WallTextureOptions WallTextureOptions::fromConfig(const core::ConfigNode& node, const WallTextureOptions& base) {
  rejectUnknown(node);
  WallTextureOptions o = base;
  if (node.has("patches")) {
    o.patches = readPatches(node, node.get<YAML::Node>("patches", YAML::Node()));
    if (!node.has("patch_fraction")) o.patch_fraction = 0.0;
  }
  o.patch_fraction = node.getNumber("patch_fraction", o.patch_fraction, 0.0, 1.0);
  if (!(o.patch_fraction > 0.0) && o.patches.empty()) {
    node.fail("patch_fraction", "value 0 leaves every surface blank (allowed: > 0 to 1, or 0 with patches)");
  }
  o.patch_size_m = node.getNumber("patch_size_m", o.patch_size_m, 0.0, kMaxPatchSizeM);
  if (!(o.patch_size_m > 0.0)) node.fail("patch_size_m", "value 0 is out of range (allowed: > 0 to 100 m)");
  o.seed = static_cast<std::uint32_t>(node.getInt("seed", o.seed, 0, kMaxSeed));
  return o;
}

void WallTextureOptions::validate() const {
  auto fail = [](const std::string& what) { throw core::ConfigError("wall_texture: " + what); };
  if (!(patch_fraction >= 0.0 && patch_fraction <= 1.0)) fail("patch_fraction must be in [0, 1]");
  if (!(patch_fraction > 0.0) && patches.empty()) fail("patch_fraction 0 needs patches");
  if (!(patch_size_m > 0.0 && patch_size_m <= kMaxPatchSizeM)) fail("patch_size_m must be in (0, 100] m");
  for (const auto& p : patches) {
    if (!p.center_W.allFinite() || !(p.size_m > 0.0 && p.size_m <= kMaxPatchSizeM)) {
      fail("patches need finite centres and sizes in (0, 100] m");
    }
  }
}

std::string WallTextureOptions::describe() const {
  std::ostringstream os;
  if (full()) {
    os << "full texture";
    return os.str();
  }
  os << "feature-poor: " << patch_fraction * 100.0 << " % in " << patch_size_m << " m patches (seed " << seed << ")";
  if (!patches.empty()) os << " + " << patches.size() << " explicit patches";
  return os.str();
}

}  // namespace aerobat::sim
