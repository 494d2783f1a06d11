#pragma once
/// \file campaign_backend.hpp
/// Where the runs of `aerobat campaign` execute: a pool of child processes on this machine
/// (`--backend local`, campaign_command.cpp) or Slurm job arrays (`--backend slurm`,
/// campaign_slurm.hpp). campaignCommand builds the runs, hands them to a backend and writes
/// the tables from what the backend reports; a backend only starts runs and says how each
/// one ended.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "aerobat/apps/campaign_command.hpp"
#include "aerobat/apps/cli.hpp"

namespace aerobat::apps {

/// One run of a campaign.
struct CampaignJob {
  std::size_t cell = 0;       ///< index into campaignCells()
  std::size_t run = 0;        ///< index among its cell's runs (seed = --seed + run)
  unsigned long seed = 0;
  std::filesystem::path dir;  ///< its output folder, DIR/<cell>/seed_<S>
};

/// Called once for each run that ended (job index, what it left), on the campaign's thread.
using CampaignRunDone = std::function<void(std::size_t job, const CampaignRunResult& result)>;

class CampaignBackend {
 public:
  virtual ~CampaignBackend() = default;
  /// How the runs execute, for the campaign's first line ("2 at a time").
  [[nodiscard]] virtual std::string where() const = 0;
  /// Execute `jobs` and report each run that ended through `done`. A run that never started
  /// (the campaign was interrupted first) is not reported: it is left out of the tables.
  /// Returns once no run is left running. Throws std::runtime_error when the runs cannot be
  /// started at all.
  virtual void run(const std::vector<CampaignJob>& jobs, const CampaignRunDone& done) = 0;
};

/// True once SIGINT or SIGTERM reached the campaign (for as long as campaignCommand runs).
[[nodiscard]] bool campaignInterrupted();

/// Create a run's folder `dir` inside the campaign folder `out`; throws std::runtime_error when
/// it cannot be made or a folder on the way is a symbolic link (it would take the outputs
/// elsewhere).
void makeCampaignRunDir(const std::filesystem::path& out, const std::filesystem::path& dir);

/// The `aerobat run` argument list of one job (argv[0] = "aerobat"): the mission, lockstep,
/// its seed, `--out dir`, --quiet --no-dds, then every `--set` and the cell's settings.
[[nodiscard]] std::vector<std::string> campaignRunArguments(const CampaignArgs& args, const CampaignCell& cell,
                                                            const CampaignJob& job);

/// What a run that ended left in `dir`: its summary.json when it exited 0 (`exited_ok`), else
/// `failure` followed by the last line of dir/run.log. `aborted` is left false.
[[nodiscard]] CampaignRunResult collectRunFolder(const std::filesystem::path& dir, bool exited_ok,
                                                 const std::string& failure);

}  // namespace aerobat::apps
