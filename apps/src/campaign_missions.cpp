// `aerobat campaign` over several missions (campaign_command.hpp: campaignOfMissions): one
// campaign per mission into its own folder, and the tables that gather them, one row per
// mission with its tags.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/campaign_backend.hpp"
#include "aerobat/apps/campaign_command.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/json_text.hpp"
#include "aerobat/apps/run_outputs.hpp"
#include "aerobat/apps/text_escape.hpp"
#include "aerobat/core/config.hpp"

namespace aerobat::apps {

namespace {

/// A mission's folder name: its file name without `.mission.yaml` / `.yaml`, folder-safe.
std::string missionFolder(const std::string& file) {
  std::string name = std::filesystem::path(file).filename().string();
  for (const char* ext : {".mission.yaml", ".yaml"}) {
    const std::string e(ext);
    if (name.size() > e.size() && name.ends_with(e)) {
      name.resize(name.size() - e.size());
      break;
    }
  }
  return folderSafe(std::move(name));
}

}  // namespace

std::string missionsTableMarkdown(const CampaignArgs& args, const std::vector<CampaignMissionResult>& missions) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << "# Campaign: " << missions.size() << " missions x " << args.runs << " runs (seeds " << args.seed << "-"
     << args.seed + static_cast<unsigned long>(args.runs) - 1 << ")\n\n";
  if (!args.sets.empty()) os << "Set in every run: `" << joined(args.sets, "`, `") << "`\n\n";
  const auto& labels = missions.front().cells;
  os << "| mission | tags |";
  for (const auto& c : labels) os << " " << campaignCellLabel(c.cell) << " |";
  os << "\n|---|---|";
  for (std::size_t i = 0; i < labels.size(); ++i) os << "---|";
  os << "\n";
  std::vector<long> ok(labels.size(), 0), done(labels.size(), 0);
  std::map<std::string, std::pair<std::vector<long>, std::vector<long>>> by_tag;
  for (const auto& m : missions) {
    os << "| " << m.name << " | " << joined(m.tags, ", ") << " |";
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      const long k = m.cells[c].successes(), n = m.cells[c].completed() - m.cells[c].aborted();
      os << " " << k << "/" << n << " |";
      if (c < ok.size()) {
        ok[c] += k;
        done[c] += n;
      }
      for (const auto& t : m.tags) {
        auto& [tk, tn] = by_tag[t];
        tk.resize(labels.size(), 0);
        tn.resize(labels.size(), 0);
        if (c < tk.size()) {
          tk[c] += k;
          tn[c] += n;
        }
      }
    }
    os << "\n";
  }
  os << "| **all** | |";
  for (std::size_t c = 0; c < ok.size(); ++c) {
    const auto [lo, hi] = wilsonInterval(ok[c], done[c]);
    os << " **" << ok[c] << "/" << done[c] << "** [" << 100.0 * lo << ", " << 100.0 * hi << "] % |";
  }
  os << "\n\nSuccesses / completed runs (aborted runs left out); the total row gives the 95 % Wilson interval.\n";
  if (!by_tag.empty()) {
    os << "\n## By tag\n\n| tag |";
    for (const auto& c : labels) os << " " << campaignCellLabel(c.cell) << " |";
    os << "\n|---|";
    for (std::size_t i = 0; i < labels.size(); ++i) os << "---|";
    os << "\n";
    for (const auto& [tag, counts] : by_tag) {
      os << "| " << tag << " |";
      for (std::size_t c = 0; c < labels.size(); ++c) {
        const auto [lo, hi] = wilsonInterval(counts.first[c], counts.second[c]);
        os << " " << counts.first[c] << "/" << counts.second[c] << " [" << 100.0 * lo << ", " << 100.0 * hi
           << "] % |";
      }
      os << "\n";
    }
  }
  std::map<std::string, long> classes;
  for (const auto& m : missions) {
    for (const auto& c : m.cells) {
      for (const auto& r : c.runs) {
        if (!r.failure_class.empty()) ++classes[r.failure_class];
      }
    }
  }
  if (!classes.empty()) {
    os << "\n## Failures by class\n\n| class | runs |\n|---|---|\n";
    for (const auto& [name, n] : classes) os << "| " << name << " | " << n << " |\n";
  }
  os << "\n## Failed runs\n\n";
  bool any = false;
  for (const auto& m : missions) {
    for (const auto& c : m.cells) {
      for (const auto& r : c.runs) {
        if (r.aborted || (r.completed && r.success)) continue;
        any = true;
        os << "- " << m.name << " (" << campaignCellLabel(c.cell) << ") seed " << r.seed << ": "
           << (r.completed ? r.outcome : "did not complete (" + r.failure + ")");
        if (!r.failure_class.empty()) os << " — **" << r.failure_class << "**: " << r.failure_detail;
        os << "\n";
      }
    }
  }
  if (!any) os << "none\n";
  os << "\nEach mission's own table: `<mission>/table.md`.\n";
  return os.str();
}

std::string missionsTableJson(const CampaignArgs& args, const std::vector<CampaignMissionResult>& missions) {
  Json j{{"runs", args.runs}, {"seed", args.seed}, {"sets", args.sets}, {"missions", Json::array()}};
  for (const auto& m : missions) {
    Json settings = Json::array();
    for (const auto& c : m.cells) {
      Json cell = Json::object();
      for (const auto& [k, v] : c.cell) cell[k] = v;
      const long k = c.successes(), n = c.completed() - c.aborted();
      const auto [lo, hi] = wilsonInterval(k, n);
      Json failed = Json::array(), outcomes = Json::object(), failures = Json::array();
      for (const auto& r : c.runs) {
        if (r.completed) outcomes[r.outcome] = outcomes.value(r.outcome, 0) + 1;
        if (!r.aborted && !(r.completed && r.success)) {
          failed.push_back(r.seed);
          failures.push_back({{"seed", r.seed}, {"class", r.failure_class}, {"detail", r.failure_detail}});
        }
      }
      settings.push_back({{"setting", cell},
                          {"label", campaignCellLabel(c.cell)},
                          {"successes", k},
                          {"completed", n},
                          {"aborted", c.aborted()},
                          {"success_ci95", {lo, hi}},
                          {"outcomes", outcomes},
                          {"failed_seeds", failed},
                          {"failures", failures}});
    }
    j["missions"].push_back(
        {{"mission", m.name}, {"file", m.file}, {"tags", m.tags}, {"folder", m.name}, {"settings", settings}});
  }
  return jsonText(j, 2) + "\n";
}

int campaignOfMissions(const CampaignArgs& args, const std::filesystem::path& exe) {
  if (!args.resume_dir.empty()) {
    throw core::ConfigError("campaign --resume: give one mission's folder (DIR/<mission>) of a campaign of several");
  }
  // Every mission and setting is checked before anything flies; folders must not collide.
  std::map<std::string, std::string> folders;
  std::vector<CampaignMissionResult> missions;
  for (const auto& file : args.missions) {
    CampaignArgs one = args;
    one.mission = file;
    one.missions = {file};
    validateCampaignSettings(one, campaignCells(one));
    CampaignMissionResult m;
    m.file = file;
    m.name = missionFolder(file);
    const auto [it, fresh] = folders.emplace(m.name, file);
    if (!fresh) {
      throw core::ConfigError("campaign: missions '" + it->second + "' and '" + file + "' would share the folder '" +
                              m.name + "'");
    }
    m.tags = loadMission(file, args.sets, args.seed).tags;
    missions.push_back(std::move(m));
  }
  const std::filesystem::path out = args.out_dir;
  prepareOutputDir(out);
  std::printf("campaign: %zu missions, each flown as its own campaign in %s/<mission>\n", missions.size(),
              out.string().c_str());
  int rc = 0;
  std::vector<CampaignMissionResult> flown;
  for (std::size_t i = 0; i < missions.size(); ++i) {
    CampaignArgs one = args;
    one.mission = missions[i].file;
    one.missions = {missions[i].file};
    one.out_dir = (out / missions[i].name).string();
    std::printf("\n== mission %zu/%zu: %s%s%s\n", i + 1, missions.size(), missions[i].name.c_str(),
                missions[i].tags.empty() ? "" : " — ", joined(missions[i].tags, ", ").c_str());
    std::fflush(stdout);
    rc |= campaignOfOneMission(one, exe, &missions[i].cells);
    flown.push_back(missions[i]);
    if (campaignInterrupted()) break;
  }
  const std::string md = missionsTableMarkdown(args, flown);
  writeFileAtomically(out / "table.md", md);
  writeFileAtomically(out / "table.json", missionsTableJson(args, flown));
  std::printf("\n%s\ntables in %s and %s\n", md.c_str(), (out / "table.md").string().c_str(),
              (out / "table.json").string().c_str());
  return rc;
}

}  // namespace aerobat::apps
