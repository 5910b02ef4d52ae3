// Reading of the task file's sections other than the settings blocks.
#include <algorithm>

#include "task_reading.hpp"

namespace contactid::task_detail {
namespace {

const std::vector<std::string> kSections = {
    "task",         "description",   "plugins",       "parameters",  "contacts",
    "states",       "initial_state", "default_state", "transitions", "incompatible",
    "segmentation", "estimation",    "noise",         "robot"};
const std::vector<std::string> kRequired = {"task", "contacts", "states", "transitions",
                                            "initial_state"};

bool is_shape(const YAML::Node& node, YAML::NodeType::value type) {
  return node.IsNull() || node.Type() == type;
}

std::vector<std::string> names_of(const std::vector<Item>& items) {
  std::vector<std::string> names;
  for (const Item& item : items) names.push_back(item.name);
  return names;
}

void read_parameters(Context& ctx, const Entry& section, TaskConfig& config) {
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, {})) {
    if (!check_name(ctx, e.key, e.line, e.path)) continue;
    ParameterSpec spec{e.key, std::nullopt, std::nullopt, e.line};
    for (const Entry& bound : read_map(ctx, e.value, e.line, e.path, {"min", "max"})) {
      const auto value = read_number(ctx, bound.value, bound.line, bound.path);
      (bound.key == "min" ? spec.min : spec.max) = value;
    }
    if (spec.min && spec.max && *spec.min > *spec.max)
      ctx.problems.error(e.line, e.path,
                         "min (" + format_number(*spec.min) + ") is greater than max (" +
                             format_number(*spec.max) + ")");
    config.parameters.push_back(spec);
  }
}

void read_contacts(Context& ctx, const Entry& section, TaskConfig& config) {
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, {})) {
    if (!check_name(ctx, e.key, e.line, e.path)) continue;
    // A contact with a bad body is still defined, so states naming it do not
    // add "unknown contact" to the real problem.
    ContactSpec spec{e.key, "", "", e.line};
    if (!e.value.IsMap()) {
      ctx.problems.error(e.line, e.path,
                         "expected {model: PLUGIN, motion: PLUGIN}, e.g. "
                         "{model: c1_tangent, motion: fixed_in_object}");
      config.contacts.push_back(spec);
      continue;
    }
    for (const Entry& field : read_map(ctx, e.value, e.line, e.path, {"model", "motion"}))
      if (auto name = read_name(ctx, field.value, field.line, field.path))
        (field.key == "model" ? spec.model : spec.motion) = *name;
    for (const char* required : {"model", "motion"})
      if (!e.value[required])
        ctx.problems.error(e.line, e.path,
                           std::string("missing '") + required +
                               "' (a contact is a contact model plus a motion constraint)");
    config.contacts.push_back(spec);
  }
}

/// True when every state was read without a problem (see read_transitions).
bool read_states(Context& ctx, const Entry& section, TaskConfig& config) {
  const std::size_t errors_before = ctx.problems.error_count();
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, {})) {
    if (!check_name(ctx, e.key, e.line, e.path)) continue;
    StateSpec spec{e.key, {}, e.line};
    if (auto items = read_name_list(ctx, e.value, e.line, e.path)) spec.contacts = names_of(*items);
    config.states.push_back(spec);
  }
  return ctx.problems.error_count() == errors_before;
}

/// True when every transition was read without a problem: a dropped successor
/// would make states look unreachable.
bool read_transitions(Context& ctx, const Entry& section, TaskConfig& config) {
  const std::size_t errors_before = ctx.problems.error_count();
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, {})) {
    auto items = read_name_list(ctx, e.value, e.line, e.path);
    config.transitions[e.key] = items ? names_of(*items) : std::vector<std::string>{};
  }
  return ctx.problems.error_count() == errors_before;
}

void read_incompatible(Context& ctx, const Entry& section, TaskConfig& config) {
  const YAML::Node& list = section.value;
  if (!list.IsSequence()) {
    if (!list.IsNull())
      ctx.problems.error(section.line, section.path,
                         "expected a list of contact pairs, e.g. [[c1, c3]]");
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = section.path + "[" + std::to_string(i) + "]";
    const std::size_t line = node_line(list[i]) != 0 ? node_line(list[i]) : section.line;
    config.lines[path] = line;
    const auto items = read_name_list(ctx, list[i], line, path);
    if (!items) continue;
    if (items->size() != 2) {
      // A repeated name has been reported already and left one item.
      if (list[i].size() != 2)
        ctx.problems.error(
            line, path,
            "expected a pair of contact names, got " + std::to_string(list[i].size()) + " names");
      continue;
    }
    config.incompatible.push_back(IncompatiblePair{(*items)[0].name, (*items)[1].name, line});
  }
}

/// Without a `plugins:` list the contacts say which plugins are needed.
void derive_plugins(TaskConfig& config) {
  for (const ContactSpec& contact : config.contacts)
    for (const std::string* name : {&contact.model, &contact.motion})
      if (!name->empty() &&
          std::find(config.plugins.begin(), config.plugins.end(), *name) == config.plugins.end())
        config.plugins.push_back(*name);
}

}  // namespace

ReadStatus read_task_sections(Context& ctx, const YAML::Node& root, TaskConfig& config) {
  ReadStatus status;
  const std::size_t root_line = node_line(root);
  if (!root.IsNull() && !root.IsMap()) {
    ctx.problems.error(root_line, "",
                       "a task configuration is a mapping of sections (task:, contacts:, "
                       "states:, ...); this document is not");
    return status;
  }
  const std::vector<Entry> sections = read_map(ctx, root, root_line, "", kSections);
  for (const Entry& e : sections) {
    const YAML::Node& v = e.value;
    if (e.key == "task") {
      if (auto name = read_name(ctx, v, e.line, e.path)) config.task = *name;
    } else if (e.key == "description") {
      if (auto text = read_text(ctx, v, e.line, e.path)) config.description = *text;
    } else if (e.key == "plugins") {
      if (auto items = read_name_list(ctx, v, e.line, e.path)) config.plugins = names_of(*items);
    } else if (e.key == "parameters") {
      read_parameters(ctx, e, config);
    } else if (e.key == "contacts") {
      read_contacts(ctx, e, config);
    } else if (e.key == "states") {
      status.states_complete = read_states(ctx, e, config);
    } else if (e.key == "initial_state") {
      if (auto name = read_name(ctx, v, e.line, e.path)) config.initial_state = *name;
    } else if (e.key == "default_state") {
      if (auto name = read_name(ctx, v, e.line, e.path)) config.default_state = *name;
    } else if (e.key == "transitions") {
      status.transitions_complete = read_transitions(ctx, e, config);
    } else if (e.key == "incompatible") {
      read_incompatible(ctx, e, config);
    } else if (e.key == "segmentation") {
      read_segmentation(ctx, e, config.segmentation);
    } else if (e.key == "estimation") {
      read_estimation(ctx, e, config.estimation);
    } else if (e.key == "noise") {
      read_noise(ctx, e, config.noise);
    } else if (e.key == "robot") {
      read_robot(ctx, e, config.robot);
    }
    const bool mapping =
        e.key == "parameters" || e.key == "contacts" || e.key == "states" || e.key == "transitions";
    const bool list = e.key == "plugins" || e.key == "incompatible";
    if ((mapping && is_shape(v, YAML::NodeType::Map)) ||
        (list && is_shape(v, YAML::NodeType::Sequence)) || (!mapping && !list && v.IsScalar()))
      status.usable.insert(e.key);
  }
  for (const std::string& section : kRequired)
    if (config.lines.find(section) == config.lines.end())
      ctx.problems.error(root_line, section, "required section '" + section + "' is missing");
  if (config.lines.find("default_state") == config.lines.end())
    config.default_state = config.initial_state;
  if (config.lines.find("plugins") == config.lines.end()) derive_plugins(config);
  return status;
}

}  // namespace contactid::task_detail
