// The estimation options a task config asks for (one place, so that the
// estimator app and the tests run the same settings).
#pragma once

#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/refine/refinement.hpp"
#include "contactid/refine/tilt_search.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid {

Estimator to_estimator(FitMethod method);

/// Whole-interval solves from `estimation:`, per-window solves and window
/// length from `segmentation:`, the circle fit, and the parameters' bounds.
EstimationOptions estimation_options(const TaskConfig& task);

/// The joint refinement's options: `estimation.refinement:` (Huber scale,
/// iterations), the circle fit's label and parameter names, max_std from
/// `estimation:`, and the same bounds as estimation_options. Whether to refine
/// at all (`enabled`) is the caller's to read.
RefinementOptions refinement_options(const TaskConfig& task);

/// `estimation.refinement.tilt_search_deg` and `_step_deg` in radians; empty
/// when there is no search (0, the default, or no tilt refined); it searches
/// the tilts the refinement estimates.
std::optional<TiltSearchOptions> tilt_search_options(const TaskConfig& task);

}  // namespace contactid
