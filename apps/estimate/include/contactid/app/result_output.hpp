// The estimator's outputs: RESULT.json and SEG.csv (DESIGN.md section 2, a
// stable contract: keys may be added, never renamed), and the readable
// summary on stdout.
#pragma once

#include <iosfwd>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/pose.hpp"
#include "contactid/refine/refinement.hpp"

namespace contactid::app {

struct RunInfo {
  std::string task_file;
  std::vector<std::string> inputs;
  std::string segmentation_source;  ///< "labels" or "automatic"
};

/// RESULT.json text: parameters {value, std, source}, segments, rim_points,
/// circle_fit, plus states (every state's unknowns, R^2, condition number),
/// windows (per-window estimates), notes and run information.
/// `extra` (an object, or null) adds keys, e.g. the automatic segmentation's.
std::string result_json(const EstimationResult& result, const std::vector<Trajectory>& inputs,
                        const RunInfo& info, const nlohmann::json& extra);

/// Per-sample state probabilities to add to SEG.csv, one column p_<state>
/// per state; none when `per_input` is null.
struct PosteriorColumns {
  std::vector<std::string> states;
  const std::vector<Eigen::MatrixXd>* per_input = nullptr;  ///< samples x states
};

/// SEG.csv: header t,state (with an input column first when there are
/// several inputs, and the posterior columns last when given), one row per
/// sample of every input in order.
void write_segmentation_csv(std::ostream& out, const EstimationResult& result,
                            const std::vector<Trajectory>& inputs,
                            const PosteriorColumns& posteriors = {});

/// Parameters with std and source, beside the truth when given; then the
/// segments and the notes.
void print_summary(std::ostream& out, const EstimationResult& result,
                   const std::vector<std::string>& parameter_order,
                   const std::optional<std::map<std::string, double>>& truth);

/// What the joint refinement gave for a run, or why it did not run.
struct RefinementReport {
  std::optional<RefinementResult> result;  ///< empty when skipped
  std::string skipped;                     ///< why it did not run; empty when it ran
  PoseNoise noise;                         ///< the noise model it weighted the residuals with
  /// "task", "estimated", "segmentation", or "joints": the encoder noise
  /// through the arm, a covariance per sample (`noise` is then its isotropic
  /// RMS reduction, for the record).
  std::string noise_source;
};

/// RESULT.json's "parameters" object: {name: {value, std, source}}.
nlohmann::json parameters_json(const std::map<std::string, ParameterEstimate>& parameters);

/// The estimate the run reports as its answer: `two_pass` with every
/// parameter the refinement determined replaced by its refined value and std
/// (source "refinement", pass 3); `two_pass` itself when the refinement was
/// skipped, is not identifiable, or does not fit the data.
EstimationResult with_refined_parameters(const EstimationResult& two_pass,
                                         const RefinementReport& report);

/// RESULT.json's "refinement" object: {skipped, identifiable, converged,
/// reason, ...} as docs/estimation.md lists them; each refined parameter
/// {value, std, crlb_std, start, two_pass_std_over_crlb}, the last with the
/// std of `two_pass` (null where the two-pass run did not determine it).
nlohmann::json refinement_json(const RefinementReport& report, const EstimationResult& two_pass);

/// The two-pass and the refined estimates side by side (value, std,
/// std/CRLB), beside the truth when given; one line instead when the
/// refinement was skipped or found nothing identifiable.
void print_refinement_summary(std::ostream& out, const RefinementReport& report,
                              const EstimationResult& two_pass,
                              const std::vector<std::string>& parameter_order,
                              const std::optional<std::map<std::string, double>>& truth);

/// {"parameters": {name: value}} of a truth JSON (the simulator's format).
std::map<std::string, double> read_truth(const std::string& path);

}  // namespace contactid::app
