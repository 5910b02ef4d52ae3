// The task network: which plugins a task needs, the global properties
// (parameters) the contact models estimate, the contacts (a contact model plus
// the motion constraint it is estimated under), the contact states and their
// allowed transitions, and the segmentation and estimation settings.
//
// Contract of the loader:
// * It validates the whole file in one pass (as Ceres' Solver::Options::IsValid
//   names the violated rule) and throws one ConfigError listing every problem,
//   one per line, as "file:line: key path: reason", sorted by line. The error's
//   file() and line() are those of the first problem. With a single problem,
//   what() is exactly that line; with several, the first line of what() says
//   how many and the problems follow.
// * A TaskConfig it returns is internally consistent: every name a state,
//   transition, incompatible pair or circle fit uses is defined; every state is
//   reachable from initial_state; every plugin a contact uses is in `plugins`.
//   Problems that do not make the network wrong (a contact no state uses, a
//   plugin no contact uses) are kept in TaskConfig::warnings, same format.
// * It loads no plugin. check_task_plugins() checks the config against the
//   plugins' descriptors, handed in through a callback, once they are loaded.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "contactid/plugin_api.hpp"

namespace contactid {

/// Least squares, or the mixed LS-TLS (exact columns stay exact).
/// ls: least squares; tls: mixed LS-TLS; iv: instrumental variables (see solve.hpp).
enum class FitMethod { ls, tls, iv };

/// Where a moving window sits relative to the sample it labels.
enum class WindowAlignment { centered, trailing, leading };

/// likelihood: noise-normalised residuals with estimation in the loop (the
/// default, docs/segmentation.md); paper: the R^2 and condition-number
/// acceptance test of Debus, Dupont & Howe, section 3.3.
enum class SegmentationMethod { likelihood, paper };

/// Where the likelihood method puts a change of state: posterior_median
/// moves each change of the likeliest sequence to the median of the
/// posteriors (segment/boundary_placement.hpp); most_likely leaves it.
enum class BoundaryRule { posterior_median, most_likely };

std::string_view to_string(FitMethod method);
std::string_view to_string(WindowAlignment alignment);
std::string_view to_string(SegmentationMethod method);
std::string_view to_string(BoundaryRule rule);

/// One global property, e.g. peg_radius. Bounds are plausibility limits.
struct ParameterSpec {
  std::string name;
  std::optional<double> min;
  std::optional<double> max;
  std::size_t line = 0;  ///< 1-based line of the name; 0 when not from a file
};

/// A contact = a contact-model plugin estimated under a motion-constraint plugin.
struct ContactSpec {
  std::string name;
  std::string model;   ///< plugin of kind contact_model
  std::string motion;  ///< plugin of kind motion_constraint
  std::size_t line = 0;
};

/// A contact state = the set of contacts active at once (empty: free).
struct StateSpec {
  std::string name;
  std::vector<std::string> contacts;
  std::size_t line = 0;
};

/// Two contacts that cannot be active together.
struct IncompatiblePair {
  std::string first;
  std::string second;
  std::size_t line = 0;
};

/// Window and acceptance defaults are the paper's (Debus, Dupont & Howe,
/// section 4.5); the likelihood method's are explained in docs/segmentation.md.
struct SegmentationSettings {
  SegmentationMethod method = SegmentationMethod::likelihood;
  std::size_t window = 30;  ///< samples per moving window, > 1
  /// The same in seconds (`window_seconds`), for logs whose rate is not
  /// known when the task is written: resolved to samples at the inputs'
  /// rate by at_sample_period (task/sample_durations.hpp). A 30-sample
  /// window spans 0.6 s at 50 Hz but 30 ms at 1 kHz, where it sees noise,
  /// not motion.
  std::optional<double> window_seconds;
  /// Likelihood method: only every window_stride-th window start is fitted
  /// (and the last), >= 1. Windows a sample apart nearly coincide, so at
  /// 1 kHz fitting all of them is wasted work. nullopt: the default,
  /// max(1, round(window / 30)) (window_stride_of, task/sample_durations.hpp),
  /// 1 for the paper's 30-sample window.
  std::optional<std::size_t> window_stride;
  std::optional<double> window_stride_seconds;  ///< the same in seconds, like window_seconds
  WindowAlignment alignment = WindowAlignment::centered;
  double r2_threshold = 0.99;      ///< paper: accept a model when R^2 >= this; in (0, 1]
  double condition_limit = 1.0e4;  ///< paper: ... and its column-scaled condition number <= this
  FitMethod estimator = FitMethod::tls;       ///< paper: the window fit
  std::size_t min_segment_samples = 10;       ///< no run of a state is shorter, >= 1
  std::optional<double> min_segment_seconds;  ///< the same in seconds, like window_seconds
  double switch_penalty = 50.0;               ///< log-likelihood cost of a change of state, >= 0
  /// The rate (Hz) switch_penalty is set for (`switch_penalty_rate`); at
  /// another rate at_sample_period scales it by sqrt(rate / this). A wrong
  /// state's run is inserted when the sum of per-sample score differences
  /// over it beats the penalty, and over a stretch of fixed duration that
  /// sum wanders by sqrt(samples): a fixed penalty lets spurious runs in at
  /// high rates (docs/segmentation.md). nullopt: used as given.
  std::optional<double> switch_penalty_rate;
  double outlier_scale = 3.0;  ///< spread of unexplained residuals in noise stds, > 1
  double residual_cap = 25.0;  ///< cap on a row's squared normalised residual, > 0
  /// Log-prior cost per sample of a contact state's sample that has lost its
  /// contact for a moment (a bounce) and scores like free, the run going on
  /// (DecoderNetwork::lift_off_cost); likelihood method only. >= 0 and
  /// finite; a large value (1e9) turns the lift-off off.
  double lift_off_cost = 3.0;
  /// Likelihood method: how far (seconds) a change between free and a
  /// contact may move to where the contact's exact condition began to fail
  /// (`onset_reach_seconds`, segment/onset_placement.hpp); 0: off. >= 0.
  double onset_reach_seconds = 0.4;
  /// Likelihood method: where a change of state goes (`boundaries`).
  BoundaryRule boundaries = BoundaryRule::posterior_median;
  std::size_t max_iterations = 10;  ///< segmentation-estimation rounds, >= 1
  /// Likelihood method: the loop's start is the proposal of global values
  /// with the most support, summed over at most this many windows' worth of
  /// samples (in stretches spread evenly over the inputs); 0: the whole log.
  /// Each proposal is scored on its own, so over a long log this scoring
  /// was most of the run (docs/performance.md, "The 10-minute log": "The start").
  std::size_t proposal_support_windows = 200;
};

/// The pose noise, when known (otherwise it is estimated from the data).
struct NoiseSettings {
  double position_std = 0.0;     ///< m, > 0
  double orientation_std = 0.0;  ///< rad, > 0
};

/// The `robot:` block, for joint-angle input through a URDF
/// (docs/robot-input.md). Which joints exist is only known once the URDF is
/// read, so joint names are checked there (contactid/robot/robot_task.hpp).
struct RobotSettings {
  std::array<double, 3> tool_position{};              ///< m, G's origin in the tool link
  std::array<double, 4> tool_quaternion{1, 0, 0, 0};  ///< G in the tool link, (w, x, y, z), unit
  std::map<std::string, double> joint_noise;  ///< encoder noise std per joint: rad (m if prismatic)
  std::size_t line = 0;                       ///< of the `robot:` key
};

/// A circle fit through the environment points of the contacts whose model
/// labels them `point_label`; its results are the three named parameters.
struct CircleFitSpec {
  std::string point_label;
  std::string center_x;
  std::string center_y;
  std::string radius;
  std::size_t line = 0;
};

/// The `estimation.refinement:` block: the joint refinement that follows the
/// two-pass estimate (contactid/refine/refinement.hpp, docs/estimation.md).
struct RefinementSettings {
  bool enabled = true;
  double huber_scale = 3.0;  ///< noise stds per sample, >= 0; 0: plain least squares
  int max_iterations = 100;  ///< Ceres iterations, >= 1
  /// Seconds left out at each end of a segment that meets another one
  /// (RefinementOptions::boundary_margin), >= 0.
  double boundary_margin_seconds = 0.1;
  double misfit_limit = 4.0;  ///< chi2/dof beyond which the models do not fit, > 1
  /// Refine by the contacts' exact conditions where every contact of a
  /// state has one (RefinementOptions::exact_conditions).
  bool exact_conditions = false;
  /// Correct the rows' least-squares estimate with instruments
  /// (RefinementOptions::instruments).
  bool instruments = true;
  /// Relaxed assumptions (RefinementOptions): the held object's axis and the
  /// environment's axes tilted by angles the refinement estimates.
  bool grasp_tilt = false;
  bool environment_tilt = false;
  /// Parameters whose values are the environment tilt's pivot x, y, z; needed
  /// with environment_tilt.
  std::vector<std::string> tilt_pivot;
  /// With a tilt and automatic segmentation: search the tilts' start on a
  /// grid of +-tilt_search_deg (0: no search) at tilt_search_step_deg before
  /// refining (contactid/refine/tilt_search.hpp).
  double tilt_search_deg = 0.0;
  double tilt_search_step_deg = 1.0;
};

struct EstimationSettings {
  FitMethod estimator = FitMethod::iv;  ///< for the whole-interval estimates
  double rank_tolerance = 1.0e-9;       ///< relative, on the unscaled singular values; in (0, 1)
  double max_std = 1.0;  ///< metres; a direction with a larger std is not identifiable, > 0
  /// A sample whose pose is further than this from the smooth prediction of
  /// its neighbours (Mahalanobis distance in noise stds, position and
  /// orientation together) is an outlier and gives no rows; 0: no screening.
  double outlier_threshold = 8.0;
  std::optional<CircleFitSpec> circle_fit;
  RefinementSettings refinement;
};

struct TaskConfig {
  std::string source;  ///< file name used in messages
  std::string task;
  std::string description;
  std::vector<std::string> plugins;  ///< in file order, no duplicates
  std::vector<ParameterSpec> parameters;
  std::vector<ContactSpec> contacts;
  std::vector<StateSpec> states;
  std::string initial_state;
  std::string default_state;                                    ///< when omitted: initial_state
  std::map<std::string, std::vector<std::string>> transitions;  ///< allowed successors
  std::vector<IncompatiblePair> incompatible;
  SegmentationSettings segmentation;
  EstimationSettings estimation;
  std::optional<NoiseSettings> noise;
  std::optional<RobotSettings> robot;

  /// 1-based line of every key and list item read, by key path: "task",
  /// "plugins[2]", "contacts.c1.model", "states.c23[1]", "transitions.c2",
  /// "segmentation.window", ...
  std::map<std::string, std::size_t, std::less<>> lines;

  /// Non-fatal findings, formatted like the errors.
  std::vector<std::string> warnings;

  /// 0 when the path was not read from a file.
  std::size_t line_of(std::string_view key_path) const;
  const ParameterSpec* find_parameter(std::string_view name) const;
  const ContactSpec* find_contact(std::string_view name) const;
  const StateSpec* find_state(std::string_view name) const;
};

/// Reads and validates a task file. Throws ConfigError (see above), also when
/// the file cannot be read (line 0).
TaskConfig load_task_config(const std::filesystem::path& path);

/// The same for text in memory; `source` names it in messages.
TaskConfig parse_task_config(std::string_view yaml, const std::string& source);

/// What check_task_plugins needs to know about one loaded plugin.
struct PluginFacts {
  PluginKind kind;
  std::vector<std::string> parameters;  ///< the descriptor's parameter names
  std::vector<std::string> derived;     ///< the descriptor's derived quantity names
  /// The parameters its exact condition reads (empty when it has none).
  std::vector<std::string> exact_parameters;
};

/// Checks the config against the plugins, reporting every problem at once as
/// parse_task_config does: a name in `plugins` or a contact's model or motion
/// that `lookup` does not know (nullopt; the message lists `known_names`), a
/// model that is not a contact model or a motion that is not a motion
/// constraint, and parameters or derived quantities of a contact's model that
/// are not declared under `parameters:` (with estimation.refinement.
/// exact_conditions, also those its exact condition reads).
void check_task_plugins(const TaskConfig& config,
                        const std::function<std::optional<PluginFacts>(const std::string&)>& lookup,
                        const std::vector<std::string>& known_names);

}  // namespace contactid
