// What the automatic segmentation adds to RESULT.json and to the summary:
// the method and noise model, the loop's iterations, the moving windows'
// diagnostics, and the agreement with a manual segmentation when the input
// has a label column (paper Fig. 9).
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>

#include "contactid/segment/agreement.hpp"
#include "contactid/segment/segmentation.hpp"

namespace contactid::app {

/// Keys "segmentation" (method, noise, iterations, converged, window_fits)
/// and, when `agreement` is given, "agreement". Window diagnostics are
/// written for every `stride`-th sample of each input (per state: t, r2,
/// condition_number, residual_std, accepted).
nlohmann::json segmentation_json(const SegmentationOutcome& outcome, SegmentationMethod method,
                                 const std::vector<std::vector<PoseMatrix>>& poses,
                                 const std::optional<Agreement>& agreement,
                                 const std::set<std::string>& contacts, std::size_t stride);

/// per_sample, per_sample_in_contact (over samples labelled one of `contacts`),
/// confusion[label][automatic], boundaries with their offsets.
nlohmann::json agreement_json(const Agreement& agreement, const std::set<std::string>& contacts);

/// The noise model, the iterations and, when given, the agreement.
void print_segmentation_summary(std::ostream& out, const SegmentationOutcome& outcome,
                                const std::optional<Agreement>& agreement,
                                const std::set<std::string>& contacts);

/// The labels the agreement is judged over: every state with contacts.
std::set<std::string> contact_states(const SegmentationSetup& setup);

}  // namespace contactid::app
