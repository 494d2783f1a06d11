#pragma once
/// \file task_defaults.hpp
/// The default timing of every task (rate, deadline, priority, CPU), from config/tasks.yaml
/// compiled into the binary: the one home of those defaults (DESIGN.md §4, STYLE.md rule 2).

#include <string>
#include <vector>

#include "aerobat/core/modes.hpp"
#include "aerobat/middleware/task_config.hpp"

namespace aerobat::apps {

/// Names of the stack's tasks (DESIGN.md §4), in the executor's tie order.
inline const std::vector<std::string> kTaskNames = {"sim",     "estimation", "mapping",  "planning",
                                                    "control", "monitor",    "telemetry"};

/// The text of config/tasks.yaml as built.
[[nodiscard]] const char* taskDefaultsYaml() noexcept;

/// The default timing of task `name` for a mission with `estimator` (config/tasks.yaml, its
/// `by_estimator` block applied). Throws core::ConfigError for an unknown task.
[[nodiscard]] middleware::TaskConfig defaultTaskConfig(const std::string& name,
                                                       core::EstimatorKind estimator = core::EstimatorKind::kTruth);

}  // namespace aerobat::apps
