#include "contactid/app/segmentation_output.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>

#include "json_number.hpp"

namespace contactid::app {
namespace {

using nlohmann::json;

json window_fits(const SegmentationOutcome& outcome,
                 const std::vector<std::vector<PoseMatrix>>& poses, std::size_t stride) {
  json inputs = json::array();
  for (std::size_t k = 0; k < outcome.windows.size(); ++k) {
    json states = json::object();
    for (const auto& [state, w] : outcome.windows[k]) {
      json t = json::array(), r2 = json::array(), cond = json::array(), rs = json::array(),
           acc = json::array();
      for (std::size_t i = 0; i < w.r2.size(); i += stride) {
        t.push_back(poses[k][i].t);
        r2.push_back(json_number(w.r2[i]));
        cond.push_back(json_number(w.condition[i]));
        rs.push_back(json_number(w.residual_std[i]));
        acc.push_back(static_cast<bool>(w.accepted[i]));
      }
      states[state] = {{"t", t},
                       {"r2", r2},
                       {"condition_number", cond},
                       {"residual_std", rs},
                       {"accepted", acc}};
    }
    inputs.push_back({{"input", k}, {"states", states}});
  }
  return inputs;
}

}  // namespace

std::set<std::string> contact_states(const SegmentationSetup& setup) {
  std::set<std::string> out;
  for (const auto& s : setup.states)
    if (!s.contacts.empty()) out.insert(s.name);
  return out;
}

json agreement_json(const Agreement& a, const std::set<std::string>& contacts) {
  json confusion = json::object();
  for (const auto& [manual, row] : a.confusion)
    for (const auto& [automatic, count] : row) confusion[manual][automatic] = count;
  json boundaries = json::array();
  for (const auto& b : a.boundaries)
    boundaries.push_back({{"input", b.input},
                          {"sample", b.sample},
                          {"from", b.from},
                          {"to", b.to},
                          {"offset_samples", b.offset ? json(*b.offset) : json(nullptr)}});
  return {{"samples", a.samples},
          {"per_sample", a.fraction()},
          {"per_sample_in_contact",
           a.fraction_over(contacts)},  // over samples labelled a contact state
          {"confusion", confusion},     // manual label -> automatic state -> samples
          {"boundaries", boundaries}};
}

json segmentation_json(const SegmentationOutcome& outcome, SegmentationMethod method,
                       const std::vector<std::vector<PoseMatrix>>& poses,
                       const std::optional<Agreement>& agreement,
                       const std::set<std::string>& contacts, std::size_t stride) {
  json iterations = json::array();
  for (const auto& it : outcome.iterations)
    iterations.push_back({{"changed_samples", it.changed_samples},
                          {"log_likelihood", json_number(it.log_likelihood)},
                          {"fixed", it.fixed}});
  json seg = {{"method", std::string(to_string(method))},
              {"boundaries", std::string(to_string(outcome.boundaries))},
              {"noise",
               {{"position_std", outcome.noise.position_std},
                {"orientation_std", outcome.noise.orientation_std},
                {"estimated", outcome.noise_estimated}}},
              {"iterations", iterations},
              {"converged", outcome.converged},
              {"cycled", outcome.cycled},
              {"chosen_iteration", outcome.chosen_iteration},
              {"proposal_support_samples", outcome.proposal_support_samples},
              {"onsets_moved", outcome.onsets_moved},
              {"window_stride", stride},
              {"window_fits", window_fits(outcome, poses, std::max<std::size_t>(stride, 1))}};
  json out = {{"segmentation", seg}};
  if (agreement) out["agreement"] = agreement_json(*agreement, contacts);
  return out;
}

void print_segmentation_summary(std::ostream& out, const SegmentationOutcome& outcome,
                                const std::optional<Agreement>& agreement,
                                const std::set<std::string>& contacts) {
  char line[256];
  std::snprintf(line, sizeof line,
                "automatic segmentation: %zu iteration(s), %s; pose noise %.3g m, %.3g deg (%s)\n",
                outcome.iterations.size(),
                outcome.converged ? "converged"
                : outcome.cycled  ? "cycling, the likeliest segmentation kept"
                                  : "not converged, the likeliest segmentation kept",
                outcome.noise.position_std,
                outcome.noise.orientation_std * 180.0 / std::numbers::pi,
                outcome.noise_estimated ? "estimated from the data" : "from the task config");
  out << line;
  std::size_t total = 0;
  for (const auto& input : outcome.states) total += input.size();
  if (outcome.proposal_support_samples > 0 && outcome.proposal_support_samples < total) {
    std::snprintf(line, sizeof line,
                  "  the loop's start chosen on %zu of the %zu samples "
                  "(segmentation.proposal_support_windows)\n",
                  outcome.proposal_support_samples, total);
    out << line;
  }
  if (outcome.onsets_moved > 0) {
    std::snprintf(line, sizeof line,
                  "  %zu change(s) from free to a contact moved to the contact's fitted onset "
                  "(segmentation.onset_reach_seconds)\n",
                  outcome.onsets_moved);
    out << line;
  }
  if (!agreement) return;
  std::snprintf(line, sizeof line,
                "agreement with the label column: %.2f%% of %zu samples, %.2f%% of those labelled "
                "a contact state\n",
                100.0 * agreement->fraction(), agreement->samples,
                100.0 * agreement->fraction_over(contacts));
  out << line;
  out << "  confusion (label: automatic=samples):\n";
  for (const auto& [manual, row] : agreement->confusion) {
    out << "    " << manual << ':';
    for (const auto& [automatic, count] : row) out << ' ' << automatic << '=' << count;
    out << '\n';
  }
  out << "  boundaries (label -> automatic, samples):\n";
  for (const auto& b : agreement->boundaries) {
    std::snprintf(line, sizeof line, "    input %zu sample %zu %s -> %s: %s\n", b.input, b.sample,
                  b.from.c_str(), b.to.c_str(),
                  b.offset ? (std::to_string(*b.offset)).c_str() : "no automatic boundary");
    out << line;
  }
}

}  // namespace contactid::app
