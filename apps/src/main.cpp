// The `aerobat` executable: dispatches to the commands of DESIGN.md §5.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "aerobat/apps/campaign_command.hpp"
#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/monitor_command.hpp"
#include "aerobat/apps/run_command.hpp"
#include "aerobat/apps/summarize_command.hpp"
#include "aerobat/apps/tool_commands.hpp"
#include "aerobat/core/config.hpp"

int main(int argc, char** argv) {
  using namespace aerobat::apps;
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    std::fputs(usageText(), all.empty() ? stderr : stdout);
    return all.empty() ? 2 : 0;
  }
  const std::string command = all[0];
  const std::vector<std::string> args(all.begin() + 1, all.end());
  try {
    if (command == "run") return runCommand(parseRunArgs(args));
    if (command == "render") return renderCommand(parseRenderArgs(args));
    if (command == "trim") return trimCommand(parseTrimArgs(args));
    if (command == "monitor") return monitorCommand(parseMonitorArgs(args));
    if (command == "summarize") {
      if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
        std::fputs(usageText(), stdout);
        return 0;
      }
      if (args.size() != 1 || args[0].empty() || args[0][0] == '-') {
        throw aerobat::core::ConfigError("summarize: expected one run folder, DIR (usage: aerobat summarize DIR)");
      }
      return summarizeCommand(args[0]);
    }
    if (command == "campaign") {
      // Runs are child processes of this very executable.
      return campaignCommand(parseCampaignArgs(args), std::filesystem::read_symlink("/proc/self/exe"));
    }
    std::fprintf(stderr, "aerobat: unknown command '%s' (see aerobat --help)\n", command.c_str());
    return 2;
  } catch (const aerobat::core::ConfigError& e) {
    std::fprintf(stderr, "aerobat: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerobat: error: %s\n", e.what());
    return 1;
  }
}
