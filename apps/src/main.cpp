// The `aerobat` executable: dispatches to the commands of DESIGN.md §5.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <variant>

#include "aerobat/apps/campaign_command.hpp"
#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/foxglove_command.hpp"
#include "aerobat/apps/monitor_command.hpp"
#include "aerobat/apps/run_command.hpp"
#include "aerobat/apps/summarize_command.hpp"
#include "aerobat/apps/tool_commands.hpp"
#include "aerobat/apps/worlds_command.hpp"
#include "aerobat/core/config.hpp"

namespace {

using namespace aerobat::apps;

/// Runs the parsed command; returns the exit code.
struct Dispatch {
  int operator()(const HelpArgs& h) const {
    std::fputs(h.text.empty() ? usageText() : h.text.c_str(), h.requested ? stdout : stderr);
    return h.requested ? 0 : 2;
  }
  int operator()(const RunArgs& a) const { return runCommand(a); }
  int operator()(const RenderArgs& a) const { return renderCommand(a); }
  int operator()(const TrimArgs& a) const { return trimCommand(a); }
  int operator()(const MonitorArgs& a) const { return monitorCommand(a); }
  int operator()(const FoxgloveArgs& a) const { return foxgloveCommand(a); }
  int operator()(const SummarizeArgs& a) const { return summarizeCommand(a.dir); }
  int operator()(const WorldsArgs& a) const { return worldsCommand(a); }
  // Runs are child processes of this very executable.
  int operator()(const CampaignArgs& a) const {
    return campaignCommand(a, std::filesystem::read_symlink("/proc/self/exe"));
  }
};

}  // namespace

int main(int argc, char** argv) {
  try {
    return std::visit(Dispatch{}, parseCommandLine(argc, argv));
  } catch (const aerobat::core::ConfigError& e) {
    std::fprintf(stderr, "aerobat: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerobat: error: %s\n", e.what());
    return 1;
  }
}
