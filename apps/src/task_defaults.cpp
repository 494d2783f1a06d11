#include "aerobat/apps/task_defaults.hpp"

#include "aerobat/core/config.hpp"

namespace aerobat::apps {

middleware::TaskConfig defaultTaskConfig(const std::string& name, core::EstimatorKind estimator) {
  bool known = false;
  for (const auto& n : kTaskNames) known |= n == name;
  if (!known) throw core::ConfigError("unknown task '" + name + "' (allowed: " + core::joinWords(kTaskNames) + ")");
  const core::ConfigNode root = core::ConfigNode::parse(taskDefaultsYaml(), "config/tasks.yaml (built in)");
  middleware::TaskConfig base = middleware::TaskConfig::fromConfig(root, name, middleware::TaskConfig::make(name, 1.0, 1.0));
  const core::ConfigNode by_estimator = root.child("by_estimator").child(std::string(core::name(estimator)));
  if (!by_estimator.has(name)) return base;
  return middleware::TaskConfig::fromConfig(by_estimator, name, base);
}

}  // namespace aerobat::apps
