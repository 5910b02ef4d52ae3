#include "contactid/app/result_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>

#include "contactid/errors.hpp"
#include "json_number.hpp"

namespace contactid::app {
namespace {

using nlohmann::json;

json solution_json(const StateEstimate& s) {
  json j;
  j["state"] = s.state;
  j["segments"] = s.segments;
  j["identifiable"] = s.solution.identifiable;
  j["r2"] = json_number(s.solution.r2);
  j["condition_number"] = json_number(s.solution.condition_number);
  j["residual_std"] = json_number(s.solution.residual_std);
  j["rows"] = s.solution.rows;
  j["fixed_from_other_states"] = s.fixed;
  j["first_pass"] = {{"identifiable", s.first_pass.identifiable},
                     {"reason", s.first_pass.reason},
                     {"condition_number", json_number(s.first_pass.condition_number)},
                     {"unidentifiable_directions", s.first_pass.unidentifiable}};
  j["samples"] = s.solution.samples;
  if (!s.solution.identifiable) {
    j["reason"] = s.solution.reason;
    j["unidentifiable_directions"] = s.solution.unidentifiable;
    return j;
  }
  j["covariance_method"] = s.solution.covariance_method;
  json unknowns = json::object();
  for (std::size_t i = 0; i < s.solution.unknowns.size(); ++i)
    unknowns[s.solution.unknowns[i]] = {{"value", s.solution.x(static_cast<Eigen::Index>(i))},
                                        {"std", json_number(s.solution.std_of(i))}};
  j["unknowns"] = unknowns;
  json derived = json::array();
  for (const auto& d : s.derived)
    derived.push_back({{"name", d.name},
                       {"contact", d.contact},
                       {"segment", s.segments.at(d.segment)},
                       {"value", d.value},
                       {"std", json_number(d.std)}});
  j["derived"] = derived;
  return j;
}

}  // namespace

json parameters_json(const std::map<std::string, ParameterEstimate>& parameters) {
  json params = json::object();
  for (const auto& [name, p] : parameters)
    params[name] = {{"value", p.value}, {"std", json_number(p.std)}, {"source", p.source}};
  return params;
}

EstimationResult with_refined_parameters(const EstimationResult& two_pass,
                                         const RefinementReport& report) {
  EstimationResult out = two_pass;
  if (!report.result || !report.result->identifiable || !report.result->fits) return out;
  for (const auto& [name, p] : report.result->parameters)
    out.parameters[name] = ParameterEstimate{p.value, p.std, "refinement", 3};
  return out;
}

std::string result_json(const EstimationResult& r, const std::vector<Trajectory>& inputs,
                        const RunInfo& info, const json& extra) {
  json j;
  j["parameters"] = parameters_json(r.parameters);

  json segs = json::array();
  for (const auto& s : r.segments)
    segs.push_back({{"input", s.input},
                    {"state", s.state},
                    {"t_begin", s.t_begin},
                    {"t_end", s.t_end},
                    {"first_sample", s.first},
                    {"last_sample", s.last}});
  j["segments"] = segs;

  json rim = json::array(), rim_detail = json::array();
  for (const auto& p : r.points) {
    rim.push_back({p.point.x(), p.point.y()});
    rim_detail.push_back(
        {{"point", {p.point.x(), p.point.y()}},
         {"std",
          {json_number(std::sqrt(p.covariance(0, 0))), json_number(std::sqrt(p.covariance(1, 1)))}},
         {"state", p.state},
         {"contact", p.contact},
         {"segment", p.segment},
         {"input", r.segments.at(p.segment).input}});
  }
  j["rim_points"] = rim;
  j["rim_point_sources"] = rim_detail;
  if (r.circle) {
    const auto& c = *r.circle;
    j["circle_fit"] = {
        {"center", {c.center.x(), c.center.y()}},
        {"radius", c.radius},
        {"rms", c.rms},
        {"method", c.method},
        {"points", c.points},
        {"center_std",
         {json_number(std::sqrt(c.covariance(0, 0))), json_number(std::sqrt(c.covariance(1, 1)))}},
        {"radius_std", json_number(std::sqrt(c.covariance(2, 2)))},
        // of (center x, center y, radius), m^2: the centre's stds are correlated
        {"covariance",
         {{json_number(c.covariance(0, 0)), json_number(c.covariance(0, 1)),
           json_number(c.covariance(0, 2))},
          {json_number(c.covariance(1, 0)), json_number(c.covariance(1, 1)),
           json_number(c.covariance(1, 2))},
          {json_number(c.covariance(2, 0)), json_number(c.covariance(2, 1)),
           json_number(c.covariance(2, 2))}}}};
  } else {
    j["circle_fit"] = nullptr;
  }

  json states = json::array();
  for (const auto& s : r.states) states.push_back(solution_json(s));
  j["states"] = states;

  json windows = json::array();
  for (const auto& w : r.windows) {
    json wj{{"state", w.state},        {"segment", w.segment},
            {"t", w.t_center},         {"identifiable", w.identifiable},
            {"r2", json_number(w.r2)}, {"condition_number", json_number(w.condition_number)}};
    if (w.identifiable) {
      json est = json::object();
      for (std::size_t i = 0; i < w.unknowns.size(); ++i)
        est[w.unknowns[i]] = {json_number(w.value(static_cast<Eigen::Index>(i))),
                              json_number(w.std(static_cast<Eigen::Index>(i)))};
      wj["estimates"] = est;  // name: [value, std]
    }
    windows.push_back(wj);
  }
  j["windows"] = windows;
  j["notes"] = r.notes;
  json in = json::array();
  for (std::size_t k = 0; k < inputs.size(); ++k)
    in.push_back({{"file", info.inputs.at(k)}, {"samples", inputs[k].size()}});
  j["run"] = {{"task", info.task_file}, {"inputs", in}, {"segmentation", info.segmentation_source}};
  if (extra.is_object())
    for (const auto& [key, value] : extra.items()) j[key] = value;
  return j.dump(2) + "\n";
}

void write_segmentation_csv(std::ostream& out, const EstimationResult& r,
                            const std::vector<Trajectory>& inputs,
                            const PosteriorColumns& posteriors) {
  const bool several = inputs.size() > 1;
  out << (several ? "input,t,state" : "t,state");
  if (posteriors.per_input)
    for (const auto& s : posteriors.states) out << ",p_" << s;
  out << '\n';
  for (const auto& s : r.segments)
    for (std::size_t i = s.first; i <= s.last; ++i) {
      if (several) out << s.input << ',';
      out << std::setprecision(17) << inputs[s.input].samples[i].t << ',' << s.state;
      if (posteriors.per_input) {
        // 6 significant digits: probabilities, not data to round-trip.
        const Eigen::MatrixXd& p = (*posteriors.per_input)[s.input];
        out << std::setprecision(6);
        for (Eigen::Index c = 0; c < p.cols(); ++c) {
          // Below 1e-12 is 0 at this precision (and keeps denormals, which
          // some readers refuse, out of the file).
          const double v = p(static_cast<Eigen::Index>(i), c);
          out << ',' << (v < 1e-12 ? 0.0 : v);
        }
      }
      out << '\n';
    }
}

void print_summary(std::ostream& out, const EstimationResult& r,
                   const std::vector<std::string>& order,
                   const std::optional<std::map<std::string, double>>& truth) {
  out << "parameters (metres):\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-16s %14s %12s  %-18s%s\n", "name", "value", "std", "source",
                truth ? "          truth    error/std" : "");
  out << line;
  for (const auto& name : order) {
    auto it = r.parameters.find(name);
    if (it == r.parameters.end()) {
      std::snprintf(line, sizeof line, "  %-16s %14s\n", name.c_str(), "not identified");
      out << line;
      continue;
    }
    const auto& p = it->second;
    std::snprintf(line, sizeof line, "  %-16s %14.7f %12.7f  %-18s", name.c_str(), p.value, p.std,
                  p.source.c_str());
    out << line;
    if (truth && truth->count(name)) {
      const double t = truth->at(name);
      std::snprintf(line, sizeof line, " %14.7f %+10.2f", t, (p.value - t) / p.std);
      out << line;
    }
    out << '\n';
  }
  out << "segments:\n";
  for (const auto& s : r.segments) {
    std::snprintf(line, sizeof line, "  input %zu  %-6s %9.3f .. %9.3f s  (%zu samples)\n", s.input,
                  s.state.c_str(), s.t_begin, s.t_end, s.size());
    out << line;
  }
  if (!r.points.empty()) {
    out << "rim points:\n";
    for (const auto& p : r.points) {
      std::snprintf(line, sizeof line, "  %-5s %-4s segment %-3zu (%.6f, %.6f) +- (%.6f, %.6f)\n",
                    p.state.c_str(), p.contact.c_str(), p.segment, p.point.x(), p.point.y(),
                    std::sqrt(p.covariance(0, 0)), std::sqrt(p.covariance(1, 1)));
      out << line;
    }
  }
  for (const auto& n : r.notes) out << "note: " << n << '\n';
}

json refinement_json(const RefinementReport& report, const EstimationResult& two_pass) {
  json j;
  j["skipped"] = !report.result.has_value();
  j["noise"] = {{"position_std", report.noise.position_std},
                {"orientation_std", report.noise.orientation_std},
                {"source", report.noise_source}};
  if (!report.result) {
    j["identifiable"] = false;
    j["converged"] = false;
    j["reason"] = report.skipped;
    return j;
  }
  const RefinementResult& r = *report.result;
  j["identifiable"] = r.identifiable;
  j["converged"] = r.converged;
  j["fits"] = r.fits;
  j["reason"] = r.reason;
  j["condition_number"] = json_number(r.condition_number);
  j["iterations"] = r.iterations;
  if (r.tilt_rounds > 0) j["tilt_rounds"] = r.tilt_rounds;
  j["samples"] = r.samples;
  j["boundary_samples_left_out"] = r.boundary_samples_left_out;
  j["residuals"] = r.residuals;
  j["unknowns"] = r.unknowns;
  j["chi2"] = json_number(r.chi2);
  j["dof"] = json_number(r.dof);
  j["std_scale"] = json_number(r.std_scale);
  j["states"] = r.states;
  j["exact_states"] = r.exact_states;
  j["notes"] = r.notes;
  json params = json::object();
  for (const auto& [name, p] : r.parameters) {
    const auto before = two_pass.parameters.find(name);
    params[name] = {{"value", json_number(p.value)},
                    {"std", json_number(p.std)},
                    {"crlb_std", json_number(p.crlb_std)},
                    {"start", json_number(p.start)},
                    {"two_pass_std_over_crlb", before == two_pass.parameters.end()
                                                   ? json(nullptr)
                                                   : json_number(before->second.std / p.crlb_std)}};
  }
  j["parameters"] = params;
  return j;
}

void print_refinement_summary(std::ostream& out, const RefinementReport& report,
                              const EstimationResult& two_pass,
                              const std::vector<std::string>& order,
                              const std::optional<std::map<std::string, double>>& truth) {
  if (!report.result) {
    out << "joint refinement: skipped: " << report.skipped << '\n';
    return;
  }
  const RefinementResult& r = *report.result;
  for (const auto& n : r.notes) out << "refinement note: " << n << '\n';
  if (!r.identifiable) {
    out << "joint refinement: no refined estimates: " << r.reason << '\n';
    return;
  }
  char line[320];
  const std::string left_out = r.boundary_samples_left_out > 0
                                   ? " (" + std::to_string(r.boundary_samples_left_out) +
                                         " near the changes of state left out)"
                                   : "";
  std::snprintf(line, sizeof line,
                "joint refinement (%zu samples%s, %zu unknowns, %d iterations%s; chi2/dof %.3g, "
                "std scale %.3g, condition number %.3g):\n",
                r.samples, left_out.c_str(), r.unknowns, r.iterations,
                r.converged ? "" : ", NOT converged", r.dof > 0 ? r.chi2 / r.dof : 0.0, r.std_scale,
                r.condition_number);
  out << line;
  if (!r.exact_states.empty()) {
    out << "  by the contacts' exact conditions:";
    for (const auto& s : r.exact_states) out << ' ' << s;
    out << '\n';
  }
  std::snprintf(line, sizeof line, "  %-16s %12s %10s %9s  %12s %10s %9s%s\n", "name", "two-pass",
                "std", "std/CRLB", "refined", "std", "std/CRLB",
                truth ? "        truth  error/std" : "");
  out << line;
  // The task's parameters, then what only the refinement estimates (the
  // relaxed assumptions' tilt angles, in radians).
  std::vector<std::string> names = order;
  for (const auto& [name, p] : r.parameters)
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  for (const auto& name : names) {
    std::snprintf(line, sizeof line, "  %-16s", name.c_str());
    out << line;
    const auto refined = r.parameters.find(name);
    const double crlb = refined == r.parameters.end() ? std::numeric_limits<double>::quiet_NaN()
                                                      : refined->second.crlb_std;
    if (const auto before = two_pass.parameters.find(name); before != two_pass.parameters.end())
      std::snprintf(line, sizeof line, " %12.7f %10.7f %9.2f", before->second.value,
                    before->second.std, before->second.std / crlb);
    else
      std::snprintf(line, sizeof line, " %32s",
                    std::find(order.begin(), order.end(), name) == order.end() ? "(refinement only)"
                                                                               : "not identified");
    out << line;
    if (refined == r.parameters.end()) {
      std::snprintf(line, sizeof line, "  %33s\n", "not identified");
      out << line;
      continue;
    }
    const RefinedParameter& p = refined->second;
    std::snprintf(line, sizeof line, "  %12.7f %10.7f %9.2f", p.value, p.std, p.std / crlb);
    out << line;
    if (truth && truth->count(name)) {
      const double t = truth->at(name);
      std::snprintf(line, sizeof line, " %12.7f %+10.2f", t, (p.value - t) / p.std);
      out << line;
    }
    out << '\n';
  }
}

std::map<std::string, double> read_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the truth file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!j.contains("parameters") || !j["parameters"].is_object())
    throw InputError(path, 0, "no \"parameters\" object");
  std::map<std::string, double> out;
  for (const auto& [k, v] : j["parameters"].items())
    if (v.is_number()) out[k] = v.get<double>();
  return out;
}

}  // namespace contactid::app
