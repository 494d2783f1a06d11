// Fuzz target: the world loader, a ROS map_server world YAML and its PGM image, as a mission's
// `world:` loads them (sim::World::loadFile). The input is the YAML text, a NUL byte, then the
// PGM file's bytes (no NUL: an empty PGM). They are written to <scratch>/world.yaml and
// <scratch>/map.pgm; the corpus' worlds name their image `map.pgm`. loadFile must either return
// a world or throw core::ConfigError (the one-line error, exit 2); any other exception
// (std::bad_alloc of a huge declared image included, issue #20 D2), a crash or a sanitizer
// report is a finding. A loaded world is queried once, so a world that loads is usable.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include <Eigen/Core>

#include "aerobat/core/config.hpp"
#include "aerobat/sim/world.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;

const aerobat::fuzz::ScratchDir& scratch() {
  static const aerobat::fuzz::ScratchDir dir;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = aerobat::fuzz::asText(data, size);
  const std::size_t nul = input.find('\0');
  const fs::path yaml = scratch().path() / "world.yaml";
  aerobat::fuzz::writeFile(yaml, input.substr(0, nul));
  aerobat::fuzz::writeFile(scratch().path() / "map.pgm", nul == std::string_view::npos ? "" : input.substr(nul + 1));
  try {
    const aerobat::sim::World w = aerobat::sim::World::loadFile(yaml);
    (void)w.describe();
    const Eigen::Vector2d mid = 0.5 * (w.boundsMin() + w.boundsMax());
    const Eigen::Vector3d p(mid.x(), mid.y(), 0.5 * w.wallHeight());
    if (std::isnan(w.signedDistance(p))) __builtin_trap();
    (void)w.occupied(p);
    if (std::isnan(w.raycast2D(mid, 0.3, 50.0).distance)) __builtin_trap();
  } catch (const aerobat::core::ConfigError& e) {
    aerobat::fuzz::refused(e);
  }
  return 0;
}
