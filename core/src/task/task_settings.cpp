// Reading of the `segmentation:` and `estimation:` blocks (with
// `estimation.circle_fit:` and `estimation.refinement:`). Each value is range
// checked here, so the engines can trust the settings they are given.
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "task_reading.hpp"

namespace contactid::task_detail {
namespace {

const std::vector<std::string> kFitMethods = {"ls", "tls", "iv"};
// Same order as the enumerators, so an index converts directly.
const std::vector<std::string> kSegmentationMethods = {"likelihood", "paper"};
// Same order as the enumerators, so an index converts directly.
const std::vector<std::string> kAlignments = {"centered", "trailing", "leading"};
// Same order as the enumerators, so an index converts directly.
const std::vector<std::string> kBoundaryRules = {"posterior_median", "most_likely"};

std::optional<std::size_t> read_count(Context& ctx, const Entry& e, long long minimum,
                                      const std::string& rule) {
  const auto value = read_integer(ctx, e.value, e.line, e.path);
  if (!value) return std::nullopt;
  if (*value < minimum) {
    ctx.problems.error(e.line, e.path, rule + " (got " + std::to_string(*value) + ")");
    return std::nullopt;
  }
  return static_cast<std::size_t>(*value);
}

/// A number that must satisfy `ok`; `rule` says which range.
template <typename Predicate>
std::optional<double> read_ranged(Context& ctx, const Entry& e, Predicate ok,
                                  const std::string& rule) {
  const auto value = read_number(ctx, e.value, e.line, e.path);
  if (!value) return std::nullopt;
  if (!ok(*value)) {
    ctx.problems.error(e.line, e.path, rule + " (got " + format_number(*value) + ")");
    return std::nullopt;
  }
  return value;
}

FitMethod fit_method(std::size_t index) {
  return index == 0 ? FitMethod::ls : index == 1 ? FitMethod::tls : FitMethod::iv;
}

void read_circle_fit(Context& ctx, const Entry& section, EstimationSettings& out) {
  if (section.value.IsNull()) return;  // `circle_fit:` left empty: no circle fit
  static const std::vector<std::string> keys = {"point_label", "center_x", "center_y", "radius"};
  if (!section.value.IsMap()) {
    ctx.problems.error(section.line, section.path, "expected a mapping with " + join_names(keys));
    return;
  }
  CircleFitSpec spec;
  spec.line = section.line;
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, keys)) {
    const auto name = read_name(ctx, e.value, e.line, e.path);
    if (!name) continue;
    if (e.key == "point_label") spec.point_label = *name;
    if (e.key == "center_x") spec.center_x = *name;
    if (e.key == "center_y") spec.center_y = *name;
    if (e.key == "radius") spec.radius = *name;
  }
  for (const std::string& key : keys)
    if (!section.value[key])
      ctx.problems.error(section.line, section.path, "missing '" + key + "'");
  out.circle_fit = spec;
}

void read_refinement(Context& ctx, const Entry& section, RefinementSettings& out) {
  static const std::vector<std::string> keys = {
      "enabled",     "huber_scale",      "max_iterations",       "misfit_limit",
      "instruments", "exact_conditions", "grasp_tilt",           "environment_tilt",
      "tilt_pivot",  "tilt_search_deg",  "tilt_search_step_deg", "boundary_margin_seconds"};
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, keys)) {
    if (e.key == "enabled") {
      if (auto b = read_bool(ctx, e.value, e.line, e.path)) out.enabled = *b;
    } else if (e.key == "exact_conditions") {
      if (auto b = read_bool(ctx, e.value, e.line, e.path)) out.exact_conditions = *b;
    } else if (e.key == "instruments") {
      if (auto b = read_bool(ctx, e.value, e.line, e.path)) out.instruments = *b;
    } else if (e.key == "grasp_tilt") {
      if (auto b = read_bool(ctx, e.value, e.line, e.path)) out.grasp_tilt = *b;
    } else if (e.key == "environment_tilt") {
      if (auto b = read_bool(ctx, e.value, e.line, e.path)) out.environment_tilt = *b;
    } else if (e.key == "tilt_pivot") {
      if (auto names = read_name_list(ctx, e.value, e.line, e.path)) {
        if (names->size() != 3)
          ctx.problems.error(e.line, e.path,
                             "expected the names of 3 parameters (the pivot's x, y and z), not " +
                                 std::to_string(names->size()));
        else
          for (const Item& item : *names) out.tilt_pivot.push_back(item.name);
      }
    } else if (e.key == "tilt_search_deg") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.0 && x <= 10.0; },
              "must be from 0 (no search) to 10 degrees"))
        out.tilt_search_deg = *v;
    } else if (e.key == "tilt_search_step_deg") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.05 && x <= 10.0; },
              "must be from 0.05 to 10 degrees"))
        out.tilt_search_step_deg = *v;
    } else if (e.key == "boundary_margin_seconds") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.0 && x <= 60.0; },
              "must be from 0 (no margin) to 60 seconds"))
        out.boundary_margin_seconds = *v;
    } else if (e.key == "huber_scale") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.0; },
              "must be at least 0 (0: plain least squares)"))
        out.huber_scale = *v;
    } else if (e.key == "misfit_limit") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 1.0; },
              "must be above 1 (chi2/dof is 1 when the noise model holds)"))
        out.misfit_limit = *v;
    } else if (e.key == "max_iterations") {
      // Ceres counts iterations in an int.
      if (auto n = read_count(ctx, e, 1, "must be at least 1")) {
        if (*n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
          ctx.problems.error(e.line, e.path,
                             "must be at most " + std::to_string(std::numeric_limits<int>::max()));
        else
          out.max_iterations = static_cast<int>(*n);
      }
    }
  }
}

}  // namespace

void read_noise(Context& ctx, const Entry& section, std::optional<NoiseSettings>& out) {
  static const std::vector<std::string> keys = {"position_std", "orientation_std"};
  if (!section.value.IsMap()) {
    ctx.problems.error(section.line, section.path, "expected a mapping with " + join_names(keys));
    return;
  }
  NoiseSettings noise;
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, keys)) {
    const auto v = read_ranged(
        ctx, e, [](double x) { return x > 0.0; }, "must be positive");
    if (!v) continue;
    if (e.key == "position_std") noise.position_std = *v;
    if (e.key == "orientation_std") noise.orientation_std = *v;
  }
  bool complete = true;
  for (const std::string& key : keys)
    if (!section.value[key]) {
      ctx.problems.error(section.line, section.path, "missing '" + key + "'");
      complete = false;
    }
  if (complete && noise.position_std > 0.0 && noise.orientation_std > 0.0) out = noise;
}

void read_segmentation(Context& ctx, const Entry& section, SegmentationSettings& out) {
  static const std::vector<std::string> keys = {"method",
                                                "window",
                                                "window_seconds",
                                                "window_stride",
                                                "window_stride_seconds",
                                                "alignment",
                                                "r2_threshold",
                                                "condition_limit",
                                                "estimator",
                                                "min_segment_samples",
                                                "min_segment_seconds",
                                                "switch_penalty",
                                                "switch_penalty_rate",
                                                "outlier_scale",
                                                "residual_cap",
                                                "lift_off_cost",
                                                "boundaries",
                                                "onset_reach_seconds",
                                                "max_iterations",
                                                "proposal_support_windows"};
  std::map<std::string, std::size_t> line_of;
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, keys)) {
    line_of[e.key] = e.line;
    if (e.key == "method") {
      if (auto i = read_choice(ctx, e.value, e.line, e.path, kSegmentationMethods))
        out.method = static_cast<SegmentationMethod>(*i);
    } else if (e.key == "switch_penalty") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.0; }, "must be at least 0"))
        out.switch_penalty = *v;
    } else if (e.key == "switch_penalty_rate") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0 && std::isfinite(x); }, "must be positive"))
        out.switch_penalty_rate = *v;
    } else if (e.key == "outlier_scale") {
      // kappa <= 1 would make an unexplained residual likelier than a fitting one.
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 1.0; }, "must be greater than 1"))
        out.outlier_scale = *v;
    } else if (e.key == "residual_cap") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0; }, "must be positive"))
        out.residual_cap = *v;
    } else if (e.key == "lift_off_cost") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.0; }, "must be at least 0"))
        out.lift_off_cost = *v;
    } else if (e.key == "onset_reach_seconds") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 0.0; }, "must be at least 0"))
        out.onset_reach_seconds = *v;
    } else if (e.key == "boundaries") {
      if (auto i = read_choice(ctx, e.value, e.line, e.path, kBoundaryRules))
        out.boundaries = static_cast<BoundaryRule>(*i);
    } else if (e.key == "max_iterations") {
      if (auto n = read_count(ctx, e, 1, "must be at least 1")) out.max_iterations = *n;
    } else if (e.key == "proposal_support_windows") {
      if (auto n = read_count(ctx, e, 0, "must be at least 0")) out.proposal_support_windows = *n;
    } else if (e.key == "window") {
      // One sample cannot be fitted and leaves no residual to judge.
      if (auto n = read_count(ctx, e, 2, "a window needs at least 2 samples")) out.window = *n;
    } else if (e.key == "window_seconds") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0 && std::isfinite(x); }, "must be positive"))
        out.window_seconds = *v;
    } else if (e.key == "window_stride") {
      if (auto n = read_count(ctx, e, 1, "must be at least 1")) out.window_stride = *n;
    } else if (e.key == "window_stride_seconds") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0 && std::isfinite(x); }, "must be positive"))
        out.window_stride_seconds = *v;
    } else if (e.key == "min_segment_seconds") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0 && std::isfinite(x); }, "must be positive"))
        out.min_segment_seconds = *v;
    } else if (e.key == "alignment") {
      if (auto i = read_choice(ctx, e.value, e.line, e.path, kAlignments))
        out.alignment = static_cast<WindowAlignment>(*i);
    } else if (e.key == "r2_threshold") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0 && x <= 1.0; }, "must be in (0, 1]"))
        out.r2_threshold = *v;
    } else if (e.key == "condition_limit") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x >= 1.0; },
              "must be at least 1 (no condition number is smaller)"))
        out.condition_limit = *v;
    } else if (e.key == "estimator") {
      if (auto i = read_choice(ctx, e.value, e.line, e.path, kFitMethods))
        out.estimator = fit_method(*i);
    } else if (e.key == "min_segment_samples") {
      if (auto n = read_count(ctx, e, 1, "must be at least 1")) out.min_segment_samples = *n;
    }
  }
  // Both forms of one duration would leave the reader to guess which wins.
  for (const auto& [samples, seconds] :
       {std::pair{"window", "window_seconds"}, std::pair{"window_stride", "window_stride_seconds"},
        std::pair{"min_segment_samples", "min_segment_seconds"}})
    if (line_of.count(samples) && line_of.count(seconds))
      ctx.problems.error(
          line_of[seconds], section.path + "." + seconds,
          std::string("give either '") + samples + "' (samples) or '" + seconds + "', not both");
}

void read_estimation(Context& ctx, const Entry& section, EstimationSettings& out) {
  static const std::vector<std::string> keys = {"estimator",  "rank_tolerance",    "max_std",
                                                "circle_fit", "outlier_threshold", "refinement"};
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, keys)) {
    if (e.key == "estimator") {
      if (auto i = read_choice(ctx, e.value, e.line, e.path, kFitMethods))
        out.estimator = fit_method(*i);
    } else if (e.key == "rank_tolerance") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0 && x < 1.0; }, "must be in (0, 1)"))
        out.rank_tolerance = *v;
    } else if (e.key == "max_std") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x > 0.0; }, "must be positive"))
        out.max_std = *v;
    } else if (e.key == "circle_fit") {
      read_circle_fit(ctx, e, out);
    } else if (e.key == "refinement") {
      read_refinement(ctx, e, out.refinement);
    } else if (e.key == "outlier_threshold") {
      if (auto v = read_ranged(
              ctx, e, [](double x) { return x == 0.0 || x >= 3.0; },
              "must be 0 (no screening) or at least 3 (fewer noise stds flag clean samples)"))
        out.outlier_threshold = *v;
    }
  }
}

}  // namespace contactid::task_detail
