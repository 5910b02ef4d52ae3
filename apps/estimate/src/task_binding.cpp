#include "contactid/app/task_binding.hpp"

#include <map>

namespace contactid::app {

std::vector<StateModel> bind_task(const TaskConfig& task, const Registry& registry) {
  std::vector<std::string> known;
  for (const auto& p : registry.plugins()) known.push_back(p.name);
  check_task_plugins(
      task,
      [&](const std::string& name) -> std::optional<PluginFacts> {
        const PluginRecord* r = registry.find(name);
        if (!r) return std::nullopt;
        return PluginFacts{r->kind, r->parameters, r->derived};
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
