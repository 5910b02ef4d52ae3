// libFuzzer target: parse_task_config on arbitrary bytes. Anything but a
// consistent TaskConfig or a ConfigError is a finding: another exception
// escapes (yaml-cpp's own included), a sanitizer fires, or the consistency
// check below aborts.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "contactid/errors.hpp"
#include "contactid/task/task_config.hpp"

namespace {

[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "task config contract violated: %s\n", what);
  std::abort();
}

bool has_plugin(const contactid::TaskConfig& config, const std::string& name) {
  return std::find(config.plugins.begin(), config.plugins.end(), name) != config.plugins.end();
}

// What task_config.hpp promises of a TaskConfig it returns.
void check_config(const contactid::TaskConfig& config) {
  if (config.find_state(config.initial_state) == nullptr) violated("initial_state undefined");
  if (config.find_state(config.default_state) == nullptr) violated("default_state undefined");
  for (const auto& state : config.states)
    for (const auto& contact : state.contacts)
      if (config.find_contact(contact) == nullptr) violated("a state uses an undefined contact");
  for (const auto& [from, successors] : config.transitions) {
    if (config.find_state(from) == nullptr) violated("a transition from an undefined state");
    for (const auto& to : successors)
      if (config.find_state(to) == nullptr) violated("a transition to an undefined state");
  }
  for (const auto& pair : config.incompatible)
    if (!config.find_contact(pair.first) || !config.find_contact(pair.second))
      violated("an incompatible pair names an undefined contact");
  for (const auto& contact : config.contacts)
    if (!has_plugin(config, contact.model) || !has_plugin(config, contact.motion))
      violated("a contact uses a plugin not listed in plugins");
  if (config.segmentation.window < 2) violated("segmentation.window < 2");
  if (!(config.segmentation.residual_cap > 0)) violated("segmentation.residual_cap <= 0");
  if (!(config.estimation.max_std > 0)) violated("estimation.max_std <= 0");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view yaml(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.yaml";
  try {
    check_config(contactid::parse_task_config(yaml, source));
  } catch (const contactid::ConfigError& e) {
    if (e.file() != source) violated("ConfigError names another file");
  }
  return 0;
}
