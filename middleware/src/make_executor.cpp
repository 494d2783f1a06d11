#include "aerobat/middleware/make_executor.hpp"

#include <string>

#include "aerobat/core/config.hpp"

namespace aerobat::middleware {

std::unique_ptr<Executor> makeExecutor(std::string_view clock_kind, const RealtimeExecutorOptions& options,
                                       ExecTime exec_time) {
  if (clock_kind == "realtime") return std::make_unique<RealtimeExecutor>(options);
  if (clock_kind == "lockstep") return std::make_unique<LockstepExecutor>(exec_time);
  throw core::ConfigError("clock '" + std::string(clock_kind) +
                          "' is not allowed (allowed: realtime, lockstep)");
}

}  // namespace aerobat::middleware
