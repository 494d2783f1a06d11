// aerobat-triage RUN_DIR...: the failure class of each run folder (apps/failure_triage.hpp),
// one line each: folder, class, evidence. Folders without a summary.json are skipped; a
// folder holding run folders (a campaign) is searched. Until `aerobat campaign` lists the
// classes itself, this is how scripts/experiments/worlds_table.py gets them.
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
  if (argc < 2) {
    std::fprintf(stderr, "usage: aerobat-triage RUN_DIR...\n");
    return 2;
  }
  for (int i = 1; i < argc; ++i) triageTree(argv[i]);
  return 0;
}
