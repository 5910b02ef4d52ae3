#include "contactid/app/stream_json.hpp"

#include <cmath>
#include <fstream>

#include "contactid/errors.hpp"
#include "json_number.hpp"

namespace contactid::app {
namespace {

using nlohmann::json;

// value and std of `name` in an {"name": {"value": v, "std": s}} object.
bool read_entry(const json& object, const std::string& name, double& value, double& std) {
  if (!object.is_object() || !object.contains(name)) return false;
  const json& e = object[name];
  if (!e.is_object() || !e.contains("value") || !e["value"].is_number()) return false;
  value = e["value"].get<double>();
  std = e.contains("std") && e["std"].is_number() ? e["std"].get<double>() : 0.0;
  return std::isfinite(value);
}

json posterior_json(const stream::StreamEngine& engine) {
  json p = json::object();
  const auto& names = engine.setup().network.states;
  for (std::size_t s = 0; s < names.size(); ++s)
    p[names[s]] = json_number(engine.last().posterior[s]);
  return p;
}

// Without a prior every global is fitted per window, the states are not told
// apart reliably on noisy data, and the estimates are off by many times their
// std (docs/streaming.md): withheld, not shown as if they held.
bool estimates_trusted(const stream::StreamEngine& engine) {
  for (const auto& f : engine.setup().fixed)
    if (!f.values.empty()) return true;
  return false;
}

constexpr const char* kWithheld =
    "no --prior: with every global fitted per window the streamed estimates are not reliable "
    "on noisy data (docs/streaming.md); give --prior RESULT.json of an offline run";

json parameters_json(const stream::StreamEngine& engine) {
  json p = json::object();
  if (engine.warming_up() || !estimates_trusted(engine)) return p;
  for (const auto& [name, e] : engine.estimates())
    p[name] = {{"value", json_number(e.value)}, {"std", json_number(e.std)}, {"source", e.source}};
  return p;
}

}  // namespace

void apply_prior(const std::string& path, stream::StreamSetup& setup) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the prior result file");
  json result;
  try {
    result = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path, 0, std::string("not a RESULT.json: ") + e.what());
  }
  if (!result.is_object() || !result.contains("parameters") || !result["parameters"].is_object())
    throw InputError(path, 0, "not a RESULT.json: no \"parameters\" object");
  setup.fixed.resize(setup.states.size());
  for (std::size_t s = 0; s < setup.states.size(); ++s) {
    const StateModel& state = setup.states[s];
    const json* own = nullptr;
    if (result.contains("states") && result["states"].is_array())
      for (const json& st : result["states"])
        if (st.is_object() && st.value("state", "") == state.name && st.contains("unknowns"))
          own = &st["unknowns"];
    // A state scored by its exact conditions reads their parameters.
    const std::vector<std::string> names =
        state.only_exact_conditions() ? state.exact_parameters() : state.global_parameters();
    for (const std::string& name : names) {
      double value = 0.0, std = 0.0;
      // The joint refinement's value, where it gave one, is the offline run's
      // best for every state; else the state's own solution, else the answer.
      const json& answer = result["parameters"];
      const bool refined = answer.contains(name) && answer[name].is_object() &&
                           answer[name].value("source", "") == "refinement";
      if (!(refined && read_entry(answer, name, value, std)) &&
          !(own && read_entry(*own, name, value, std)) && !read_entry(answer, name, value, std))
        continue;  // not in the prior: fitted per window
      setup.fixed[s].values[name] = value;
      if (std::isfinite(std) && std > 0.0) setup.fixed[s].covariance[name][name] = std * std;
    }
  }
}

json sample_line(const stream::StreamEngine& engine, const PoseSample& sample,
                 const std::string* label) {
  const auto& step = engine.last();
  json j;
  j["t"] = sample.t;
  j["line"] = sample.line;
  j["sample"] = step.sample;
  if (label) j["label"] = *label;
  if (step.warming_up) j["warming_up"] = true;
  j["state"] = engine.setup().network.states[step.state];
  j["posterior"] = posterior_json(engine);
  j["parameters"] = parameters_json(engine);
  return j;
}

json final_line(const stream::StreamEngine& engine, const std::string& reason,
                const PoseSample* last) {
  json j;
  j["final"] = true;
  j["reason"] = reason;
  j["samples"] = engine.samples();
  if (last) {
    j["t"] = last->t;
    j["line"] = last->line;
  }
  j["state"] = engine.setup().network.states[engine.last().state];
  j["posterior"] = posterior_json(engine);
  j["parameters"] = parameters_json(engine);
  json states = json::object();
  for (std::size_t s = 0; s < engine.setup().states.size() && !engine.warming_up(); ++s) {
    if (engine.setup().states[s].contacts.empty()) continue;
    const stream::GlobalEstimate e = engine.state_estimate(s);
    json st = {{"samples", e.samples},
               {"segments", e.segments},
               {"identifiable", e.identifiable},
               {"within_bounds", e.within_bounds},
               {"condition_number", json_number(e.condition)}};
    if (e.identifiable && estimates_trusted(engine)) {
      json unknowns = json::object();
      const auto& names = engine.global_names(s);
      for (std::size_t k = 0; k < names.size(); ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        unknowns[names[k]] = {{"value", json_number(e.value(kk))}, {"std", json_number(e.std(kk))}};
      }
      st["unknowns"] = unknowns;
    }
    states[engine.setup().states[s].name] = st;
  }
  j["states"] = states;
  if (!estimates_trusted(engine)) j["parameters_withheld"] = kWithheld;
  if (engine.noise()) {
    j["noise"] = {{"position_std", engine.noise()->position_std},
                  {"orientation_std", engine.noise()->orientation_std},
                  {"estimated", engine.noise_estimated()},
                  {"samples", engine.noise()->samples}};
  } else {
    j["noise"] = nullptr;
  }
  return j;
}

}  // namespace contactid::app
