// aerobat-triage RUN_DIR...: the failure class of each run folder (apps/failure_triage.hpp),
// one line each: folder, class, evidence. Folders without a summary.json are skipped; a
// folder holding run folders (a campaign) is searched. `aerobat campaign` lists the same
// classes in its tables; this tool classifies single runs and older campaigns.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "aerobat/apps/failure_triage.hpp"
#include "aerobat/core/config.hpp"

namespace {

void triageTree(const std::filesystem::path& p) {
  if (std::filesystem::exists(p / "summary.json")) {
    try {
      const auto t = aerobat::apps::triageRun(p);
      std::printf("%s\t%s\t%s\n", p.string().c_str(), aerobat::apps::failureClassName(t.failure), t.detail.c_str());
    } catch (const std::exception& e) {
      std::printf("%s\terror\t%s\n", p.string().c_str(), e.what());
    }
    return;
  }
  if (!std::filesystem::is_directory(p)) return;
  std::vector<std::filesystem::path> children;
  for (const auto& e : std::filesystem::directory_iterator(p)) {
    if (e.is_directory()) children.push_back(e.path());
  }
  std::sort(children.begin(), children.end());
  for (const auto& c : children) triageTree(c);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aerobat-triage: the failure class of each run folder (a campaign folder is searched)",
               "aerobat-triage"};
  std::vector<std::string> dirs;
  app.add_option("RUN_DIR", dirs, "run or campaign folders")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "aerobat-triage: %s (usage: aerobat-triage RUN_DIR...)\n", e.what());
    return 2;
  }
  for (const auto& d : dirs) triageTree(d);
  return 0;
}
