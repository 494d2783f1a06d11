// Fuzz target: the mission loader, a mission YAML plus `--set` overrides, as `aerobat run
// MISSION --set k=v ...` loads them (apps::loadMission). The input is the mission file's text;
// a line that is exactly "#--set" ends it, and every line after that is one override. The
// mission is written to <scratch>/missions/fuzz.yaml beside links to the shipped worlds and
// airframes (so "../worlds/hallway.yaml" resolves as in config/missions/), and the current
// directory is <scratch>, holding a link `config` to the shipped config/ (so an override
// `world=config/worlds/zigzag.yaml` resolves as from the source tree). loadMission must either
// return a mission or throw core::ConfigError (the one-line error, exit 2); any other
// exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "aerobat/apps/mission.hpp"
#include "aerobat/core/config.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSetMarker = "\n#--set\n";

/// The scratch folder laid out like config/, made the current directory once.
const fs::path& missionFile() {
  static const aerobat::fuzz::ScratchDir scratch;
  static const fs::path file = [] {
    const fs::path config = aerobat::fuzz::sourceDir() / "config";
    fs::create_directory(scratch.path() / "missions");
    fs::create_directory_symlink(config / "worlds", scratch.path() / "worlds");
    fs::create_directory_symlink(config / "airframes", scratch.path() / "airframes");
    fs::create_directory_symlink(config, scratch.path() / "config");
    fs::current_path(scratch.path());
    return scratch.path() / "missions" / "fuzz.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = aerobat::fuzz::asText(data, size);
  const std::size_t marker = input.find(kSetMarker);
  const std::string_view yaml = input.substr(0, marker == std::string_view::npos ? input.size() : marker + 1);
  std::vector<std::string> sets;
  if (marker != std::string_view::npos) sets = aerobat::fuzz::splitAt(input.substr(marker + kSetMarker.size()), "\n");
  const fs::path& file = missionFile();
  aerobat::fuzz::writeFile(file, yaml);
  try {
    const aerobat::apps::Mission m = aerobat::apps::loadMission(file, sets);
    (void)m.describe();
  } catch (const aerobat::core::ConfigError& e) {
    aerobat::fuzz::refused(e);
  }
  return 0;
}
