#include "aerobat/planning/transcription_solver.hpp"

#include "aerobat/planning/direct_transcription.hpp"
#include "ipopt_transcription.hpp"

namespace aerobat::planning {

std::unique_ptr<TranscriptionSolver> makeTranscriptionSolver(const model::FixedWingDynamics& dynamics,
                                                             const TranscriptionOptions& options) {
  switch (options.solver) {
    case TranscriptionBackend::kIpopt: return std::make_unique<IpoptTranscription>(dynamics, options);
    case TranscriptionBackend::kCeres: break;
  }
  return std::make_unique<DirectTranscription>(dynamics, options);
}

}  // namespace aerobat::planning
