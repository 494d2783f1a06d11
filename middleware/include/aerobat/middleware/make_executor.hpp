#pragma once
/// \file make_executor.hpp
/// Pick the executor at run time from the `--clock` value (DESIGN.md §5).

#include <memory>
#include <string_view>

#include "aerobat/middleware/executor.hpp"
#include "aerobat/middleware/lockstep_executor.hpp"
#include "aerobat/middleware/realtime_executor.hpp"

namespace aerobat::middleware {

/// "realtime" -> RealtimeExecutor(options), "lockstep" -> LockstepExecutor(exec_time). Throws
/// core::ConfigError for anything else, naming the allowed values.
[[nodiscard]] std::unique_ptr<Executor> makeExecutor(std::string_view clock_kind,
                                                     const RealtimeExecutorOptions& options = {},
                                                     ExecTime exec_time = ExecTime::kInjected);

}  // namespace aerobat::middleware
