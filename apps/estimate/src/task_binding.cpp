#include "contactid/app/task_binding.hpp"

#include <map>

#include "contactid/errors.hpp"

namespace contactid::app {

namespace {

// A plugin the task needs that the registry refused (missing symbol, wrong
// ABI, ...) is a plugin error with the registry's reason, not an "unknown
// plugin" config error: the file is there, it is broken.
void refuse_broken_plugins(const TaskConfig& task, const Registry& registry) {
  for (const auto& name : task.plugins) {
    if (registry.find(name)) continue;
    for (const auto& r : registry.refused())
      if (r.path.stem().string() == "contactid_plugin_" + name)
        throw PluginError("plugin '" + name + "' (" + r.path.string() +
                          ") was refused: " + r.reason);
  }
}

}  // namespace

std::vector<StateModel> bind_task(const TaskConfig& task, const Registry& registry) {
  refuse_broken_plugins(task, registry);
  std::vector<std::string> known;
  for (const auto& p : registry.plugins()) known.push_back(p.name);
  check_task_plugins(
      task,
      [&](const std::string& name) -> std::optional<PluginFacts> {
        const PluginRecord* r = registry.find(name);
        if (!r) return std::nullopt;
        return PluginFacts{r->kind, r->parameters, r->derived, r->exact_parameters};
      },
      known);

  std::map<std::string, BoundContact> contacts;
  for (const auto& c : task.contacts) {
    try {
      contacts.emplace(c.name, bind_contact(c.name, registry.create_contact_model(c.model),
                                            registry.create_motion_constraint(c.motion)));
    } catch (const PluginError& e) {
      throw ConfigError(task.source, c.line, "contacts." + c.name + ": " + e.what());
    }
  }
  std::vector<StateModel> states;
  for (const auto& s : task.states) {
    StateModel m{s.name, {}};
    for (const auto& c : s.contacts) m.contacts.push_back(contacts.at(c));
    states.push_back(std::move(m));
  }
  return states;
}

}  // namespace contactid::app
