// Consistency of the network a task file describes: every name used is
// defined, and the segmentation can reach every state it may be asked for.
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

#include "task_reading.hpp"

namespace contactid::task_detail {
namespace {

template <typename Spec>
std::vector<std::string> names_of(const std::vector<Spec>& specs) {
  std::vector<std::string> names;
  for (const Spec& spec : specs) names.push_back(spec.name);
  return names;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string item_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

class NetworkCheck {
 public:
  NetworkCheck(ProblemList& problems, const ReadStatus& status, const TaskConfig& config)
      : problems_(problems),
        status_(status),
        config_(config),
        contacts_(names_of(config.contacts)),
        states_(names_of(config.states)) {}

  void run() {
    if (usable("contacts")) {
      check_state_contacts();
      check_incompatible();
      check_contacts_used();
      if (usable("plugins")) check_plugins_listed();
    }
    // A state whose list was unreadable looks empty, like free.
    if (status_.states_complete) check_distinct_states();
    if (usable("states")) {
      if (usable("transitions")) check_transitions();
      check_state_name("initial_state", config_.initial_state);
      if (config_.lines.count("default_state") != 0)
        check_state_name("default_state", config_.default_state);
      if (status_.transitions_complete && contains(states_, config_.initial_state))
        check_reachable();
    }
    check_circle_fit();
    check_tilt_pivot();
    check_tilt_search();
    check_exact_conditions();
  }

 private:
  bool usable(const std::string& section) const { return status_.usable.count(section) != 0; }
  std::size_t line(const std::string& path) const { return config_.line_of(path); }

  void unknown(const std::string& path, const std::string& what, const std::string& name,
               const std::vector<std::string>& defined) {
    problems_.error(line(path), path,
                    "unknown " + what + " '" + name + "'; defined: " + join_names(defined));
  }

  void check_state_contacts() {
    for (const StateSpec& state : config_.states)
      for (std::size_t i = 0; i < state.contacts.size(); ++i)
        if (!contains(contacts_, state.contacts[i]))
          unknown(item_path("states." + state.name, i), "contact", state.contacts[i], contacts_);
  }

  // Two states with the same contacts are accepted on the same evidence, so
  // the segmentation could never choose between them.
  void check_distinct_states() {
    std::map<std::vector<std::string>, const StateSpec*> seen;
    for (const StateSpec& state : config_.states) {
      std::vector<std::string> key = state.contacts;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = seen.emplace(key, &state);
      if (!fresh)
        problems_.error(state.line, "states." + state.name,
                        "has the same contacts as state '" + it->second->name + "' (line " +
                            std::to_string(it->second->line) +
                            "); the segmentation could not tell them apart");
    }
  }

  void check_incompatible() {
    for (std::size_t i = 0; i < config_.incompatible.size(); ++i) {
      const IncompatiblePair& pair = config_.incompatible[i];
      const std::string path = item_path("incompatible", i);
      bool known = true;
      for (const std::string* name : {&pair.first, &pair.second}) {
        if (!contains(contacts_, *name)) {
          problems_.error(pair.line, path,
                          "unknown contact '" + *name + "'; defined: " + join_names(contacts_));
          known = false;
        }
      }
      if (!known) continue;
      for (const StateSpec& state : config_.states)
        if (contains(state.contacts, pair.first) && contains(state.contacts, pair.second))
          problems_.error(state.line, "states." + state.name,
                          "holds contacts '" + pair.first + "' and '" + pair.second +
                              "', declared incompatible at line " + std::to_string(pair.line));
    }
  }

  void check_contacts_used() {
    for (const ContactSpec& contact : config_.contacts) {
      const bool used =
          std::any_of(config_.states.begin(), config_.states.end(),
                      [&](const StateSpec& s) { return contains(s.contacts, contact.name); });
      if (!used)
        problems_.warning(contact.line, "contacts." + contact.name,
                          "contact '" + contact.name + "' is used by no state");
    }
  }

  void check_plugins_listed() {
    std::vector<std::string> used;
    for (const ContactSpec& contact : config_.contacts) {
      for (const auto& [field, name] :
           {std::pair{"model", &contact.model}, std::pair{"motion", &contact.motion}}) {
        if (name->empty()) continue;
        used.push_back(*name);
        if (!contains(config_.plugins, *name)) {
          const std::string path = "contacts." + contact.name + "." + field;
          problems_.error(line(path), path,
                          "plugin '" + *name + "' is not listed under plugins: (line " +
                              std::to_string(line("plugins")) + ")");
        }
      }
    }
    for (std::size_t i = 0; i < config_.plugins.size(); ++i)
      if (!contains(used, config_.plugins[i]))
        problems_.warning(line(item_path("plugins", i)), item_path("plugins", i),
                          "plugin '" + config_.plugins[i] + "' is used by no contact");
  }

  void check_transitions() {
    for (const auto& [from, successors] : config_.transitions) {
      const std::string path = "transitions." + from;
      if (!contains(states_, from)) unknown(path, "state", from, states_);
      for (std::size_t i = 0; i < successors.size(); ++i)
        if (!contains(states_, successors[i]))
          unknown(item_path(path, i), "state", successors[i], states_);
    }
    for (const StateSpec& state : config_.states)
      if (config_.transitions.count(state.name) == 0)
        problems_.warning(
            state.line, "states." + state.name,
            "no transitions out of state '" + state.name + "': once entered it is never left");
  }

  void check_state_name(const std::string& key, const std::string& name) {
    if (!name.empty() && !contains(states_, name)) unknown(key, "state", name, states_);
  }

  void check_reachable() {
    std::vector<std::string> reached{config_.initial_state};
    std::deque<std::string> queue{config_.initial_state};
    while (!queue.empty()) {
      const auto it = config_.transitions.find(queue.front());
      queue.pop_front();
      if (it == config_.transitions.end()) continue;
      for (const std::string& next : it->second)
        if (contains(states_, next) && !contains(reached, next)) {
          reached.push_back(next);
          queue.push_back(next);
        }
    }
    for (const StateSpec& state : config_.states)
      if (!contains(reached, state.name))
        problems_.error(state.line, "states." + state.name,
                        "state '" + state.name + "' is not reachable from initial_state '" +
                            config_.initial_state + "' through the transitions");
  }

  void check_circle_fit() {
    const auto& fit = config_.estimation.circle_fit;
    // A broken parameters: section has been reported; its names would be guesses.
    if (!fit || (config_.lines.count("parameters") != 0 && !usable("parameters"))) return;
    const std::vector<std::string> parameters = names_of(config_.parameters);
    std::vector<std::string> seen;
    for (const auto& [key, name] :
         {std::pair{"center_x", &fit->center_x}, std::pair{"center_y", &fit->center_y},
          std::pair{"radius", &fit->radius}}) {
      const std::string path = std::string("estimation.circle_fit.") + key;
      if (name->empty()) continue;
      if (!contains(parameters, *name))
        problems_.error(line(path), path,
                        "unknown parameter '" + *name +
                            "'; declared under parameters: " + join_names(parameters));
      else if (contains(seen, *name))
        problems_.error(line(path), path,
                        "parameter '" + *name + "' is already a result of this circle fit");
      seen.push_back(*name);
    }
  }

  // The search runs the whole pipeline once per cell (~0.3 s each at 50 Hz):
  // a grid beyond kMaxTiltSearchSide cells across is a mistyped step, and
  // would run for hours.
  static constexpr int kMaxTiltSearchSide = 21;

  void check_tilt_search() {
    const RefinementSettings& r = config_.estimation.refinement;
    if (!(r.tilt_search_deg > 0.0)) return;
    const std::string at = "estimation.refinement.tilt_search_deg";
    if (!r.environment_tilt && !r.grasp_tilt)
      problems_.error(line(at), at,
                      "searches a start for the tilts the refinement estimates, and none is: "
                      "set environment_tilt or grasp_tilt: true");
    const double step = std::min(r.tilt_search_step_deg, r.tilt_search_deg);
    const int side = 2 * static_cast<int>(std::floor(r.tilt_search_deg / step + 1e-9)) + 1;
    if (side > kMaxTiltSearchSide)
      problems_.error(line(at), at,
                      "the search grid would be " + std::to_string(side) + " x " +
                          std::to_string(side) + " cells, one pipeline run each (at most " +
                          std::to_string(kMaxTiltSearchSide) +
                          " across): raise tilt_search_step_deg or lower tilt_search_deg");
  }

  // Not built: the exact conditions with the tilts free (refine() refuses it
  // too). On exact poses the solver did not converge with an environment
  // tilt, and with a grasp tilt the two-pass start lost the circle.
  void check_exact_conditions() {
    const RefinementSettings& r = config_.estimation.refinement;
    if (!r.exact_conditions || !(r.environment_tilt || r.grasp_tilt)) return;
    const std::string at = "estimation.refinement.exact_conditions";
    problems_.error(line(at), at,
                    "cannot be combined with grasp_tilt or environment_tilt in this version: "
                    "refine the tilts by rows, or the exact conditions without tilts");
  }

  void check_tilt_pivot() {
    const RefinementSettings& r = config_.estimation.refinement;
    if (config_.lines.count("parameters") != 0 && !usable("parameters")) return;
    const std::string path = "estimation.refinement.tilt_pivot";
    if (r.environment_tilt && r.tilt_pivot.empty()) {
      const std::string at = "estimation.refinement.environment_tilt";
      problems_.error(line(at), at,
                      "needs tilt_pivot: the parameters of the point the environment turns "
                      "about (e.g. [hole_center_x, hole_center_y, surface_height])");
      return;
    }
    const std::vector<std::string> parameters = names_of(config_.parameters);
    for (const std::string& name : r.tilt_pivot)
      if (!contains(parameters, name))
        problems_.error(line(path), path,
                        "unknown parameter '" + name +
                            "'; declared under parameters: " + join_names(parameters));
  }

  ProblemList& problems_;
  const ReadStatus& status_;
  const TaskConfig& config_;
  const std::vector<std::string> contacts_;
  const std::vector<std::string> states_;
};

}  // namespace

void check_network(ProblemList& problems, const ReadStatus& status, const TaskConfig& config) {
  NetworkCheck(problems, status, config).run();
}

}  // namespace contactid::task_detail
