// contactid-estimate: geometry of a held object and its environment from a
// tool-pose stream (DESIGN.md section 2 fixes this command line).
#include <algorithm>
#include <boost/program_options.hpp>
#include <fstream>
#include <iostream>
#include <numbers>
#include <stdexcept>

#include "contactid/app/exit_codes.hpp"
#include "contactid/app/outlier_report.hpp"
#include "contactid/app/report_launch.hpp"
#include "contactid/app/result_output.hpp"
#include "contactid/app/segmentation_output.hpp"
#include "contactid/app/stream_mode.hpp"
#include "contactid/app/task_binding.hpp"
#include "contactid/app/tilt_search_output.hpp"
#include "contactid/errors.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/io/pose_io.hpp"
#include "contactid/refine/refinement.hpp"
#include "contactid/robot/joint_input.hpp"
#include "contactid/robot/joint_noise.hpp"
#include "contactid/segment/pose_noise.hpp"
#include "contactid/task/sample_durations.hpp"

namespace po = boost::program_options;
using namespace contactid;

namespace {

constexpr const char* kVersion = "contactid-estimate 0.1.0";

// More threads than this is a typo, not a machine.
constexpr long kMaxThreads = 256;

struct Options {
  std::string task;
  std::vector<std::string> inputs;
  std::string output;
  std::string segmentation;
  std::vector<std::string> plugin_dirs;
  std::string truth;
  std::string report;  ///< folder for contactid-report, empty: none
  std::string robot;   ///< URDF: the inputs are joint logs (docs/robot-input.md)
  std::string base;    ///< the chain's first link
  std::string tool;    ///< the chain's last link
  bool use_labels = false;
  bool list_plugins = false;
  bool stream = false;    ///< --stream: poses from stdin, JSON lines out (docs/streaming.md)
  std::string prior;      ///< with --stream: RESULT.json of an offline run
  std::size_t every = 1;  ///< with --stream: a line every Nth sample
  long threads = 0;       ///< for the file mode's scoring and estimation; 0 = every core
};

/// The joint-input summary in RESULT.json (key "robot").
nlohmann::json robot_json(const Options& opt, const robot::JointInputs& in, bool noise_used) {
  nlohmann::json j = {{"urdf", opt.robot},
                      {"base", opt.base},
                      {"tool", opt.tool},
                      {"joints", in.chain.joint_names()},
                      {"limit_warnings", in.warnings}};
  if (in.noise) {
    const auto& n = *in.noise;
    j["joint_noise"] = {{"position_std", n.isotropic.position_std},
                        {"orientation_std", n.isotropic.orientation_std},
                        {"position_std_range", {n.position_std_min, n.position_std_max}},
                        {"orientation_std_range", {n.orientation_std_min, n.orientation_std_max}},
                        {"position_anisotropy", n.position_anisotropy},
                        {"used_by_pipeline", noise_used}};
  }
  return j;
}

/// Joint logs put through the forward kinematics into report-ready pose files.
std::vector<std::string> write_report_poses(const Options& opt,
                                            const std::vector<Trajectory>& inputs) {
  std::vector<std::string> files;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const auto path =
        std::filesystem::path(opt.report) / ("fk_poses_" + std::to_string(k) + ".csv");
    std::ofstream out(path);
    io::write_pose_csv(out, inputs[k]);
    if (!out) throw InputError(path.string(), 0, "cannot write the forward-kinematics poses");
    files.push_back(path.string());
  }
  return files;
}

/// Pose noise below this (m and rad) is the rounding of the poses'
/// coordinates (2.2e-16 of values of order 1), not noise: an exact log that
/// holds still most of the time estimates 1e-17, and weighting by that
/// measures round-off.
constexpr double kRoundingNoise = 1e-12;

/// The joint refinement of the two-pass `result`, weighted by the noise the
/// segmentation used (automatic mode) or, with --use-labels, by the task's
/// noise: block or else the noise estimated from the poses. Exact data has
/// no noise to weight with: then, and when refine() refuses the problem, the
/// report says why it was skipped.
app::RefinementReport refine_result(const TaskConfig& task, const std::vector<StateModel>& states,
                                    const std::vector<std::vector<PoseMatrix>>& poses,
                                    const EstimationResult& result,
                                    const std::optional<SegmentationOutcome>& outcome,
                                    const robot::JointInputs* joint_noise,
                                    const RefinementOptions& options) {
  app::RefinementReport report;
  if (joint_noise && joint_noise->joint_std && joint_noise->noise) {
    // Encoder noise through the arm: each sample's own 6 x 6 covariance, not
    // the isotropic reduction the segmentation uses (it is anisotropic,
    // changes along the trajectory, and correlates position with orientation).
    report.noise = joint_noise->noise->isotropic;
    report.noise_source = "joints";
    const robot::JointInputs& j = *joint_noise;
    const auto covariance = [&j](std::size_t input, std::size_t sample) {
      return robot::pose_covariance(j.chain, j.logs.at(input).sample(sample), *j.joint_std);
    };
    try {
      report.result = refine(states, poses, result, covariance, options);
    } catch (const std::invalid_argument& e) {
      report.skipped = e.what();
    }
    return report;
  }
  if (outcome) {
    report.noise = outcome->noise;
    report.noise_source = outcome->noise_estimated ? "estimated" : "task";
  } else if (task.noise) {
    report.noise = {task.noise->position_std, task.noise->orientation_std, 0};
    report.noise_source = "task";
  } else {
    report.noise = estimate_pose_noise(poses, options.threads);
    report.noise_source = "estimated";
  }
  if (!(report.noise.position_std > kRoundingNoise) &&
      !(report.noise.orientation_std > kRoundingNoise)) {
    report.skipped =
        "the pose noise is zero (exact data?): nothing to weight the residuals with; give a "
        "noise: block to refine";
    return report;
  }
  try {
    report.result = refine(states, poses, result, report.noise, options);
  } catch (const std::invalid_argument& e) {
    report.skipped = e.what();
  }
  return report;
}

int run(const Options& opt) {
  std::vector<std::filesystem::path> dirs(opt.plugin_dirs.begin(), opt.plugin_dirs.end());
  const Registry registry(dirs);
  if (opt.list_plugins) {
    std::cout << format_plugin_list(registry);
    return app::kOk;
  }
  TaskConfig task = load_task_config(opt.task);
  for (const auto& w : task.warnings) std::cerr << "warning: " << w << '\n';
  const std::vector<StateModel> states = app::bind_task(task, registry);

  std::vector<Trajectory> inputs;
  std::optional<robot::JointInputs> joints;
  bool noise_from_joints = false;
  if (!opt.robot.empty()) {
    joints = robot::read_joint_inputs(opt.robot, opt.base, opt.tool, opt.inputs, task);
    for (const auto& w : joints->warnings) std::cerr << "warning: " << w << '\n';
    inputs = joints->poses;
    // From here on the pipeline sees poses and, when the task gives joint
    // noise but no pose noise, the propagated noise as if it were configured.
    const bool task_noise = task.noise.has_value();
    task.noise = robot::pipeline_noise(task, *joints);
    noise_from_joints = !task_noise && task.noise.has_value();
    std::cout << "joint input: " << joints->chain.dof() << " joints, " << opt.base << " -> "
              << opt.tool << " in " << opt.robot << '\n';
    if (joints->noise)
      std::cout << "joint noise propagated to the pose: " << joints->noise->isotropic.position_std
                << " m, " << joints->noise->isotropic.orientation_std * 180.0 / std::numbers::pi
                << " deg (RMS over the samples; position std " << joints->noise->position_std_min
                << " to " << joints->noise->position_std_max << " m)"
                << (task_noise          ? "; the task's noise: block is used instead"
                    : noise_from_joints ? ""
                                        : "; zero: the noise is estimated from the data")
                << '\n';
  } else {
    if (task.robot)
      std::cerr << "warning: " << task.source
                << ": the robot: block is ignored: the inputs are poses (no --robot)\n";
    for (const auto& f : opt.inputs) inputs.push_back(io::read_pose_file(f));
  }
  std::vector<std::vector<PoseMatrix>> poses;
  for (const auto& t : inputs) poses.push_back(to_matrices(t));
  const OutlierScreen screen =
      app::screen_inputs(task, inputs, poses, std::cerr, static_cast<unsigned>(opt.threads));
  if (needs_sample_period(task.segmentation)) {
    const double period = common_sample_period(inputs);
    task.segmentation = at_sample_period(task.segmentation, period);
    std::cout << describe_durations(task.segmentation, period) << '\n';
  }
  EstimationOptions options = estimation_options(task);
  options.threads = static_cast<unsigned>(opt.threads);

  EstimationResult result;
  nlohmann::json extra;
  std::optional<SegmentationOutcome> outcome;
  std::optional<Agreement> agreement;
  std::set<std::string> contacts;
  std::optional<TiltSearchResult> tilt_search;
  nlohmann::json extra_search;
  std::vector<std::vector<PoseMatrix>> model_poses;
  RefinementOptions refinement_start = refinement_options(task);
  refinement_start.threads = options.threads;
  if (opt.use_labels) {
    result = estimate_segments(states, poses, segments_from_labels(inputs), options);
  } else {
    for (const auto& input : inputs)
      if (const auto warning = short_window_warning(task.segmentation, input))
        std::cerr << "warning: " << *warning << '\n';
    const SegmentationSetup setup = segmentation_setup(task, states, options);
    contacts = app::contact_states(setup);
    const auto search_options = tilt_search_options(task);
    if (search_options && task.estimation.refinement.enabled) {
      tilt_search = search_tilt(setup, poses, refinement_options(task), *search_options);
      extra_search = app::tilt_search_json(*tilt_search);
    }
    if (tilt_search && tilt_search->found) {
      // The search's segmentation and estimate are in the tilted axes; so
      // are the report's per-window estimates.
      outcome = std::move(tilt_search->outcome);
      model_poses = untilted_poses(poses, tilt_search->angles, tilt_search->pivot);
      refinement_start.initial_tilt = tilt_search->angles;
    } else {
      outcome = segment_and_estimate(setup, poses);
    }
    result = outcome->estimate;
    if (std::all_of(inputs.begin(), inputs.end(),
                    [](const Trajectory& t) { return t.has_labels(); })) {
      std::vector<std::vector<std::string>> labels;
      for (const auto& t : inputs) labels.push_back(t.labels);
      agreement = compare_segmentations(outcome->states, labels);
      // A label the segmentation cannot give disagrees on every sample; say
      // so rather than leave a low agreement to be puzzled over.
      for (const auto& [label, row] : agreement->confusion)
        if (std::none_of(states.begin(), states.end(),
                         [&](const StateModel& m) { return m.name == label; }))
          result.notes.push_back("label '" + label +
                                 "' is not a state of the task: its samples count as "
                                 "disagreements in the agreement with the label column");
    }
    extra =
        app::segmentation_json(*outcome, setup.method, model_poses.empty() ? poses : model_poses,
                               agreement, contacts, task.segmentation.window);
    if (tilt_search) extra["tilt_search"] = std::move(extra_search);
  }

  extra["outliers"] = app::outliers_json(screen, inputs);
  extra["time_gaps"] = app::time_gaps_json(inputs, std::cerr);
  if (joints) extra["robot"] = robot_json(opt, *joints, noise_from_joints);
  std::optional<app::RefinementReport> refinement;
  if (task.estimation.refinement.enabled) {
    refinement = refine_result(task, states, poses, result, outcome,
                               joints && noise_from_joints ? &*joints : nullptr, refinement_start);
    extra["refinement"] = app::refinement_json(*refinement, result);
    if (!refinement->skipped.empty())
      std::cerr << "note: joint refinement skipped: " << refinement->skipped << '\n';
  }
  // RESULT.json's `parameters` are the run's answer: the refined values where
  // the refinement determined them; the two-pass values stay beside them.
  const EstimationResult reported =
      refinement ? app::with_refined_parameters(result, *refinement) : result;
  if (refinement && refinement->result && refinement->result->identifiable &&
      refinement->result->fits)
    extra["two_pass_parameters"] = app::parameters_json(result.parameters);
  if (refinement && refinement->result && !refinement->result->fits)
    std::cerr << "warning: the estimates do not fit the data: the joint refinement's chi2/dof is "
              << refinement->result->chi2 / refinement->result->dof << " (limit "
              << task.estimation.refinement.misfit_limit
              << ", 1 when the contact models and the noise model hold); the segmentation or "
                 "the task network is likely wrong (RESULT.json refinement.notes)\n";
  const app::RunInfo info{opt.task, opt.inputs, opt.use_labels ? "labels" : "automatic"};
  {
    std::ofstream out(opt.output);
    if (!out) throw InputError(opt.output, 0, "cannot write the result file");
    out << app::result_json(reported, inputs, info, extra);
  }
  if (!opt.segmentation.empty()) {
    std::ofstream out(opt.segmentation);
    if (!out) throw InputError(opt.segmentation, 0, "cannot write the segmentation file");
    // Automatic segmentation adds each sample's state probabilities.
    app::PosteriorColumns posteriors;
    if (outcome) posteriors = {outcome->posterior_states, &outcome->posteriors};
    app::write_segmentation_csv(out, result, inputs, posteriors);
  }
  std::vector<std::string> order;
  for (const auto& p : task.parameters) order.push_back(p.name);
  std::optional<std::map<std::string, double>> truth;
  if (!opt.truth.empty()) truth = app::read_truth(opt.truth);
  if (tilt_search) app::print_tilt_search(std::cout, *tilt_search);
  app::print_summary(std::cout, reported, order, truth);
  if (refinement)
    app::print_refinement_summary(std::cout, *refinement, result, order, truth);
  else
    std::cout << "joint refinement: off (estimation.refinement.enabled: false)\n";
  if (outcome) app::print_segmentation_summary(std::cout, *outcome, agreement, contacts);
  std::cout << "wrote " << opt.output
            << (opt.segmentation.empty() ? "" : " and " + opt.segmentation) << '\n';
  if (!opt.report.empty() &&
      !app::launch_report({opt.report, opt.output, opt.segmentation,
                           joints ? write_report_poses(opt, inputs) : opt.inputs, opt.task,
                           opt.truth}))
    return app::kReportFailed;
  if (result.parameters.empty()) {
    std::cerr << "contactid-estimate: not identifiable: no parameter is determined by the data\n";
    return app::kNotIdentifiable;
  }
  return app::kOk;
}

/// Empty when --robot, --base, --tool and the inputs fit together.
std::string robot_usage_problem(const Options& opt) {
  if (!opt.robot.empty() && (opt.base.empty() || opt.tool.empty()))
    return "--robot needs --base LINK and --tool LINK: the links of the URDF the chain runs "
           "between";
  if (opt.robot.empty() && (!opt.base.empty() || !opt.tool.empty()))
    return "--base and --tool need --robot ROBOT.urdf";
  if (opt.robot.empty())
    for (const auto& f : opt.inputs)
      if (robot::looks_like_joint_log(f))
        return "'" + f +
               "' has a t column but no pose columns (px ... qz): if it is a joint log, give "
               "--robot ROBOT.urdf --base LINK --tool LINK";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  std::string config_file;
  po::options_description desc(
      "Usage: contactid-estimate --task TASK.yaml --input POSES.csv [--input MORE.csv ...]\n"
      "                          --output RESULT.json [--segmentation SEG.csv] [--plugins DIR]\n"
      "                          [--truth TRUTH.json] [--report DIR]\n"
      "       joint logs: add --robot ROBOT.urdf --base LINK --tool LINK, --input JOINTS.csv\n"
      "       streaming:  --stream --task TASK.yaml [--prior RESULT.json] [--every N] < POSES.csv\n"
      "Exit codes: 0 ok, 2 usage, 3 bad input data, 4 bad task config, 5 not identifiable,\n"
      "            6 plugin error, 8 report failed (after the outputs are written),\n"
      "            1 internal error (7 is reserved; this version does not use it).\nOptions");
  desc.add_options()("help,h", "print this help and exit")("version", "print the version and exit")(
      "task", po::value(&opt.task), "task network (YAML)")(
      "input", po::value(&opt.inputs)->composing(),
      "pose stream (CSV or TUM); several are trials of the same peg and hole")(
      "output", po::value(&opt.output), "RESULT.json to write")(
      "segmentation", po::value(&opt.segmentation), "SEG.csv to write (t,state per sample)")(
      "plugins", po::value(&opt.plugin_dirs)->composing(),
      "extra plugin folder, searched before CONTACTID_PLUGIN_PATH and the installed plugins")(
      "use-labels", po::bool_switch(&opt.use_labels),
      "segment by the input's label column instead of automatically (without it, the\n"
      "segmentation is automatic and, when every input has a label column, compared with it)")(
      "truth", po::value(&opt.truth), "truth JSON to print beside the estimates")(
      "report", po::value(&opt.report),
      "folder to write the figures and index.html into (contactid-report; SEG.csv goes "
      "there too when --segmentation is not given)")(
      "robot", po::value(&opt.robot),
      "URDF of the robot: the inputs are joint logs (t, one column per joint of the chain,\n"
      "named as in the URDF), turned into tool poses by forward kinematics")(
      "base", po::value(&opt.base), "with --robot: the chain's first link (the pose frame W)")(
      "tool", po::value(&opt.tool),
      "with --robot: the chain's last link (G, after robot.tool_offset of the task)")(
      "list-plugins", po::bool_switch(&opt.list_plugins),
      "list the plugins found, from where, and those refused, then exit")(
      "config", po::value(&config_file), "file of option=value lines (same names as above)")(
      "stream", po::bool_switch(&opt.stream),
      "read pose CSV lines from standard input (or the one --input) as they arrive and write\n"
      "one JSON line per sample: state, causal posterior and, with --prior, estimates\n"
      "(docs/streaming.md)")(
      "prior", po::value(&opt.prior),
      "with --stream: RESULT.json of an offline run; its estimates are held while scoring\n"
      "and updated by the stream")("every", po::value(&opt.every),
                                   "with --stream: a JSON line for every Nth sample only")(
      "threads", po::value(&opt.threads),
      "threads for the segmentation and estimation of file input (default 0: every core);\n"
      "the results are the same for any number");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("config")) {
      std::ifstream in(vm["config"].as<std::string>());
      if (!in) {
        std::cerr << "contactid-estimate: cannot open --config file '"
                  << vm["config"].as<std::string>() << "'\n";
        return app::kUsageError;
      }
      try {
        po::store(po::parse_config_file(in, desc), vm);
      } catch (const po::error& e) {
        // A task network given as --config reads as a bad option file.
        const std::string file = vm["config"].as<std::string>();
        const bool yaml = file.ends_with(".yaml") || file.ends_with(".yml");
        std::cerr << "contactid-estimate: --config file '" << file << "': " << e.what()
                  << (yaml ? "; --config takes option=value lines, a task network is given "
                             "with --task"
                           : "")
                  << " (see --help)\n";
        return app::kUsageError;
      }
    }
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << '\n';
      return app::kOk;
    }
    if (vm.count("version")) {
      std::cout << kVersion << " (plugin ABI " << kPluginAbiVersion << ")\n";
      return app::kOk;
    }
    if (opt.stream) {
      std::string problem;
      if (opt.task.empty()) problem = "--stream needs --task TASK.yaml";
      if (opt.inputs.size() > 1) problem = "--stream reads one stream (at most one --input)";
      if (!opt.robot.empty() || opt.use_labels || !opt.output.empty() || !opt.report.empty() ||
          !opt.segmentation.empty())
        problem =
            "--stream writes JSON lines to stdout; --robot, --use-labels, --output, "
            "--segmentation and --report apply to file input only";
      if (opt.every == 0) problem = "--every must be at least 1";
      if (!problem.empty()) {
        std::cerr << "contactid-estimate: " << problem << " (see --help)\n";
        return app::kUsageError;
      }
    } else if (!opt.prior.empty() || vm.count("every")) {
      std::cerr << "contactid-estimate: --prior and --every need --stream (see --help)\n";
      return app::kUsageError;
    }
    if (!opt.list_plugins && !opt.stream) {
      std::string missing;
      if (opt.task.empty()) missing += " --task";
      if (opt.inputs.empty()) missing += " --input";
      if (opt.output.empty()) missing += " --output";
      if (!missing.empty()) {
        std::cerr << "contactid-estimate: missing" << missing << " (see --help)\n";
        return app::kUsageError;
      }
      if (opt.threads < 0 || opt.threads > kMaxThreads) {
        std::cerr << "contactid-estimate: --threads must be 0 (every core) or a count from 1 to "
                  << kMaxThreads << ", not " << opt.threads << " (see --help)\n";
        return app::kUsageError;
      }
      if (const std::string problem = robot_usage_problem(opt); !problem.empty()) {
        std::cerr << "contactid-estimate: " << problem << " (see --help)\n";
        return app::kUsageError;
      }
    }
  } catch (const po::error& e) {
    std::cerr << "contactid-estimate: " << e.what() << " (see --help)\n";
    return app::kUsageError;
  }
  try {
    if (opt.stream)
      return app::run_stream({opt.task, opt.prior, opt.inputs.empty() ? "" : opt.inputs.front(),
                              opt.plugin_dirs, opt.every},
                             std::cout, std::cerr);
    if (!opt.report.empty() && opt.segmentation.empty())
      opt.segmentation = app::report_segmentation_path(opt.report);
    return run(opt);
  } catch (const InputError& e) {
    std::cerr << "contactid-estimate: bad input: " << e.what() << '\n';
    return app::kInputError;
  } catch (const ConfigError& e) {
    std::cerr << "contactid-estimate: bad task config: " << e.what() << '\n';
    return app::kConfigError;
  } catch (const PluginError& e) {
    std::cerr << "contactid-estimate: plugin error: " << e.what() << '\n';
    return app::kPluginError;
  } catch (const NotIdentifiable& e) {
    std::cerr << "contactid-estimate: not identifiable: " << e.what() << '\n';
    return app::kNotIdentifiable;
  } catch (const std::exception& e) {
    std::cerr << "contactid-estimate: internal error: " << e.what() << '\n';
    return app::kInternalError;
  }
}
