// Fuzz target: the `aerobat` command line. The input is the argument list after the program
// name, one argument per line (or per NUL byte), e.g. "run\nconfig/missions/hallway.yaml\n
// --seed\n7\n". It is handed, as argv, to parseCommandLine — what main() calls — which must
// either return a command or throw core::ConfigError (the one-line error, exit 2); nothing
// runs. Any other exception, a crash or a sanitizer report is a finding. The interface is
// argv on purpose: it stays when the parser underneath is replaced (#21).
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "aerobat/apps/cli.hpp"
#include "aerobat/core/config.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace aerobat::apps;

/// What a parsed command promises its runner: the files it names are not empty names (an
/// empty one would fail later with a message that names nothing).
struct NamesFiles {
  bool operator()(const HelpArgs&) const { return true; }
  bool operator()(const RunArgs& a) const { return !a.mission.empty(); }
  bool operator()(const CampaignArgs& a) const {
    return !a.resume_dir.empty() || (!a.mission.empty() && !a.out_dir.empty());
  }
  bool operator()(const MonitorArgs&) const { return true; }
  bool operator()(const FoxgloveArgs&) const { return true; }
  bool operator()(const RenderArgs& a) const { return !a.world.empty(); }
  bool operator()(const TrimArgs& a) const { return !a.airframe.empty(); }
  bool operator()(const SummarizeArgs& a) const { return !a.dir.empty(); }
  bool operator()(const WorldsArgs& a) const { return !a.out_dir.empty() && a.count >= 1; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = aerobat::fuzz::splitAt(aerobat::fuzz::asText(data, size), std::string_view("\n\0", 2));
  args.insert(args.begin(), "aerobat");
  std::vector<const char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);  // argv[argc] is null, as the kernel hands it to main()
  try {
    const CommandLine cmd = parseCommandLine(static_cast<int>(args.size()), argv.data());
    if (!std::visit(NamesFiles{}, cmd)) __builtin_trap();
  } catch (const aerobat::core::ConfigError& e) {
    aerobat::fuzz::refused(e);
  }
  return 0;
}
