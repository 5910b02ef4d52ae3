// Turns a validated task configuration into the plugin objects it names.
#pragma once

#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/registry.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid::app {

/// Checks the task against the registry's plugins (ConfigError listing every
/// problem, with lines) and binds every state's contacts. The returned
/// objects keep their plugin libraries loaded.
std::vector<StateModel> bind_task(const TaskConfig& task, const Registry& registry);

}  // namespace contactid::app
