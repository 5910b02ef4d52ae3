// check_task_plugins: the task file against the descriptors of the plugins it
// names, once the registry has loaded them.
#include <algorithm>
#include <tuple>

#include "contactid/task/task_config.hpp"
#include "problem_list.hpp"

namespace contactid {
namespace {

std::string_view kind_name(PluginKind kind) {
  return kind == PluginKind::contact_model ? "a contact model" : "a motion constraint";
}

bool declared(const TaskConfig& config, const std::string& name) {
  return config.find_parameter(name) != nullptr;
}

// The names of `lists` not declared under parameters:, each once, in order.
std::vector<std::string> undeclared(const TaskConfig& config,
                                    std::initializer_list<const std::vector<std::string>*> lists) {
  std::vector<std::string> out;
  for (const auto* list : lists)
    for (const std::string& name : *list)
      if (!declared(config, name) && std::find(out.begin(), out.end(), name) == out.end())
        out.push_back(name);
  return out;
}

}  // namespace

void check_task_plugins(const TaskConfig& config,
                        const std::function<std::optional<PluginFacts>(const std::string&)>& lookup,
                        const std::vector<std::string>& known_names) {
  task_detail::ProblemList problems(config.source);
  const std::string known = "; known: " + task_detail::join_names(known_names);
  std::vector<std::string> used;

  for (const ContactSpec& contact : config.contacts) {
    for (const auto& [field, name, wanted] :
         {std::tuple{"model", &contact.model, PluginKind::contact_model},
          std::tuple{"motion", &contact.motion, PluginKind::motion_constraint}}) {
      const std::string path = "contacts." + contact.name + "." + field;
      const std::size_t line = config.line_of(path) != 0 ? config.line_of(path) : contact.line;
      used.push_back(*name);
      const std::optional<PluginFacts> facts = lookup(*name);
      if (!facts) {
        problems.error(line, path, "unknown plugin '" + *name + "'" + known);
        continue;
      }
      if (facts->kind != wanted) {
        problems.error(line, path,
                       "plugin '" + *name + "' is " + std::string(kind_name(facts->kind)) +
                           ", but " + field + " needs " + std::string(kind_name(wanted)));
        continue;
      }
      if (wanted != PluginKind::contact_model) continue;
      const std::vector<std::string> missing =
          undeclared(config, {&facts->parameters, &facts->derived});
      if (!missing.empty())
        problems.error(line, path,
                       "missing parameters: " + task_detail::join_names(missing) + " (plugin '" +
                           *name + "' estimates them; declare them under parameters:)");
      if (!config.estimation.refinement.exact_conditions) continue;
      const std::vector<std::string> unread = undeclared(config, {&facts->exact_parameters});
      if (!unread.empty())
        problems.error(line, path,
                       "missing parameters: " + task_detail::join_names(unread) + " (the exact " +
                           "condition of plugin '" + *name +
                           "' reads them, and estimation.refinement.exact_conditions is on; " +
                           "declare them under parameters:)");
    }
  }

  // Names a contact uses have been reported at the contact; the others here.
  for (std::size_t i = 0; i < config.plugins.size(); ++i) {
    const std::string& name = config.plugins[i];
    if (std::find(used.begin(), used.end(), name) != used.end() || lookup(name)) continue;
    const std::string path = "plugins[" + std::to_string(i) + "]";
    problems.error(config.line_of(path), path, "unknown plugin '" + name + "'" + known);
  }
  problems.throw_if_errors();
}

}  // namespace contactid
