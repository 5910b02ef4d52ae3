#include "contactid/estimate/task_options.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

#include "contactid/task/sample_durations.hpp"

namespace contactid {

Estimator to_estimator(FitMethod m) {
  return m == FitMethod::ls ? Estimator::ls : m == FitMethod::tls ? Estimator::tls : Estimator::iv;
}

namespace {

using Bounds = std::map<std::string, std::pair<double, double>>;

/// Plausibility bounds of the parameters that have any (an open side is infinite).
Bounds parameter_bounds(const TaskConfig& task) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Bounds bounds;
  for (const auto& p : task.parameters)
    if (p.min || p.max) bounds[p.name] = {p.min.value_or(-inf), p.max.value_or(inf)};
  return bounds;
}

}  // namespace

EstimationOptions estimation_options(const TaskConfig& task) {
  EstimationOptions o;
  o.solve.estimator = to_estimator(task.estimation.estimator);
  o.solve.rank_tolerance = task.estimation.rank_tolerance;
  o.solve.max_std = task.estimation.max_std;
  o.window_solve = o.solve;
  o.window_solve.estimator = to_estimator(task.segmentation.estimator);
  o.window = task.segmentation.window;
  // The report's per-window estimates at the scoring's stride: windows a
  // sample apart are nearly the same fit, and at 1 kHz every start made this
  // a third of the whole run (O(n W) rows) and RESULT.json 10,000 windows long.
  o.window_stride = window_stride_of(task.segmentation);
  if (task.estimation.circle_fit) {
    o.point_label = task.estimation.circle_fit->point_label;
    o.circle_center_x = task.estimation.circle_fit->center_x;
    o.circle_center_y = task.estimation.circle_fit->center_y;
    o.circle_radius = task.estimation.circle_fit->radius;
  }
  o.bounds = parameter_bounds(task);
  return o;
}

RefinementOptions refinement_options(const TaskConfig& task) {
  RefinementOptions o;
  if (const auto& fit = task.estimation.circle_fit) {
    o.point_label = fit->point_label;
    o.circle_center_x = fit->center_x;
    o.circle_center_y = fit->center_y;
    o.circle_radius = fit->radius;
  }
  o.huber_scale = task.estimation.refinement.huber_scale;
  o.misfit_limit = task.estimation.refinement.misfit_limit;
  o.max_iterations = task.estimation.refinement.max_iterations;
  o.boundary_margin = task.estimation.refinement.boundary_margin_seconds;
  o.exact_conditions = task.estimation.refinement.exact_conditions;
  o.instruments = task.estimation.refinement.instruments;
  o.grasp_tilt = task.estimation.refinement.grasp_tilt;
  o.environment_tilt = task.estimation.refinement.environment_tilt;
  for (std::size_t a = 0; a < task.estimation.refinement.tilt_pivot.size() && a < 3; ++a)
    o.tilt_pivot[a] = task.estimation.refinement.tilt_pivot[a];
  o.max_std = task.estimation.max_std;
  o.bounds = parameter_bounds(task);
  return o;
}

std::optional<TiltSearchOptions> tilt_search_options(const TaskConfig& task) {
  const RefinementSettings& r = task.estimation.refinement;
  if (!(r.environment_tilt || r.grasp_tilt) || !(r.tilt_search_deg > 0.0)) return std::nullopt;
  constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
  TiltSearchOptions o;
  o.range = r.tilt_search_deg * kRadiansPerDegree;
  o.step = std::min(r.tilt_search_step_deg, r.tilt_search_deg) * kRadiansPerDegree;
  o.environment = r.environment_tilt;
  o.grasp = r.grasp_tilt;
  return o;
}

}  // namespace contactid
