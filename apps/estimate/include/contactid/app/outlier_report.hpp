// What the estimator tolerates in its inputs but reports: outliers (found by
// the screening run on every input before estimation) and gaps in time, on
// stderr and in RESULT.json ("outliers", "time_gaps").
#pragma once

#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "contactid/pose.hpp"
#include "contactid/segment/pose_outliers.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid::app {

/// Screens `poses` (one per input, marking outliers excluded) with the
/// task's noise (or the data's) and estimation.outlier_threshold; warns on
/// `warnings` naming the first few flagged lines, and more loudly when so
/// many are flagged that the noise model, not the data, is the likelier fault.
/// On `threads` threads (0: every core); the same result for any number.
OutlierScreen screen_inputs(const TaskConfig& task, const std::vector<Trajectory>& inputs,
                            std::vector<std::vector<PoseMatrix>>& poses, std::ostream& warnings,
                            unsigned threads = 1);

/// {"threshold", "screened_samples", "count", "noise": {position_std,
/// orientation_std, estimated}, "samples": [{"input", "sample", "line", "t",
/// "distance"}]}.
nlohmann::json outliers_json(const OutlierScreen& screen, const std::vector<Trajectory>& inputs);

/// Gaps in t: steps longer than 3 times the input's median step. They are
/// accepted (windows count samples, so a window then spans the gap), but
/// reported: [{"input", "line" (the sample after the gap), "t_before",
/// "t_after", "seconds"}], and each named on `warnings`.
nlohmann::json time_gaps_json(const std::vector<Trajectory>& inputs, std::ostream& warnings);

}  // namespace contactid::app
