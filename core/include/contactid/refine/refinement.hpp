// Joint refinement (DESIGN.md section 5): one nonlinear least-squares problem
// over every segment of every input, the task's global parameters shared by
// all of them, each segment's window constants its own, and the environment
// points with the point label (rim points) placed exactly on the circle of the
// circle-fit parameters: x = cx + R cos g, y = cy + R sin g, one angle g per
// point. The residuals are the contacts' closure rows, b - A y, at every
// sample, whitened by their covariance under the pose noise evaluated at the
// current y (orientation noise enters A as well as b: errors in variables, so
// the weights move with the estimate), under a Huber loss. This is what every
// contact plugin gets, since it needs nothing beyond the rows the plugin
// already gives.
//
// It starts from the two-pass result. Ceres solves it and ceres::Covariance
// gives the covariance. Beside it, the Cramér-Rao bound of the same model is
// computed from scratch (analytic Jacobians of the rows at the estimate, the
// window constants and angles eliminated): the oracle for Ceres' covariance
// and the yardstick for the two-pass stds.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/segment/pose_noise.hpp"

namespace contactid {

struct RefinementOptions {
  std::string point_label = "rim";
  /// Circle-fit parameter names; when all three are set and the start has a
  /// circle, the labelled points lie on it exactly.
  std::string circle_center_x, circle_center_y, circle_radius;
  /// Huber scale on a sample's whitened residual norm, in noise stds; 0 is
  /// plain least squares.
  double huber_scale = 3.0;
  int max_iterations = 100;
  /// A parameter whose Cramér-Rao std exceeds this (metres) is not identifiable.
  double max_std = 1.0;
  /// Beyond this column-scaled condition number of the whitened Jacobian
  /// the problem is not identifiable. Three insertions from 120 deg apart
  /// give ~270; one insertion from one heading ~3.5e4, with the centre's
  /// coordinate across the approach the weak direction (DESIGN.md section 3).
  double condition_limit = 1e4;
  /// Beyond this chi2/dof the contact models do not fit the data (a wrong
  /// segmentation, a wrong task network): the result says so (`fits`), and
  /// its values are not the run's answer. Up to it, a misfit beyond the
  /// noise model's 3-sigma range scales the stds instead.
  double misfit_limit = 4.0;
  /// Refine the states whose contacts all have exact conditions
  /// (ContactModel::exact_residual) by those instead of their rows: no
  /// per-segment constants, no anticipated motion, the contact found where
  /// the surfaces touch (for the peg, wherever on the rim), with the circle's
  /// parameters read directly. Other states keep their rows, with a note.
  /// Not combined with the tilts in this version: with grasp_tilt or
  /// environment_tilt the refinement is by rows, with a note.
  bool exact_conditions = false;
  /// Correct the rows' weighted least-squares solution to the instrumented
  /// one (the neighbours' rows as instruments, as the two-pass IV): it stays
  /// consistent where the motion excites the parameters little (nearly
  /// upright c23 at 1% clearance, where least squares is biased by several
  /// std); the stds are its sandwich. Not with exact conditions or free
  /// tilts (those refine by least squares, with a note).
  bool instruments = true;
  /// Seconds left out at each end of a segment where it meets the next or
  /// the previous one of the same input (0: none). A change of state is
  /// found where the new state's evidence overtakes the old one's, which,
  /// when the motion starts or ends at rest, is some tens of milliseconds
  /// off the physical change: the samples between are near the old contact
  /// but not in it. Each moves the estimate by little, but their number
  /// grows with the log, and at 1 kHz over minutes they bias it by several
  /// std (docs/accuracy.md, "Samples near the changes of state"). At most a
  /// quarter of a segment's duration goes at each end.
  double boundary_margin = 0.1;
  /// Plausibility bounds by name (as EstimationOptions::bounds): a state of
  /// the start outside them does not take part.
  std::map<std::string, std::pair<double, double>> bounds;
  /// Relaxed assumptions (the paper's 3 and 4): the held object's axis turned
  /// from G's z by two angles (grasp_tilt_x, grasp_tilt_y), and the
  /// environment turned from W's axes by two more (environment_tilt_x, _y)
  /// about the point named by tilt_pivot, the parameters of its x, y, z
  /// (e.g. the hole centre on the surface). Radians, refined with the rest
  /// and reported beside it; a tilt the data does not determine (condition
  /// number, or a Cramér-Rao std above max_tilt_std) is dropped with a note.
  bool grasp_tilt = false;
  bool environment_tilt = false;
  std::array<std::string, 3> tilt_pivot;
  /// Where the refined angles start (grasp x, y, environment x, y; radians),
  /// e.g. from search_environment_tilt (tilt_search.hpp), whose start
  /// `outcome` is then in the tilted environment's axes. Angles not refined
  /// are zero whatever this says.
  std::array<double, 4> initial_tilt{};
  double max_tilt_std = 0.01745;  ///< radians (1 degree)
  /// Threads that build the samples' rows, weights and moments (0: every
  /// core; resolve_threads). The result is the same for any number; with
  /// more than one, the noise covariance callback (PoseCovarianceAt) is
  /// called from several threads at once. The solve itself runs on one:
  /// Ceres' threaded evaluation sums the cost in thread order.
  unsigned threads = 1;
};

struct RefinedParameter {
  double value = 0.0;
  double std = 0.0;       ///< from ceres::Covariance, scaled by `std_scale`
  double crlb_std = 0.0;  ///< Cramér-Rao bound at the estimate under the noise model
  double start = 0.0;     ///< the two-pass value it started from
};

struct RefinementResult {
  bool identifiable = false;
  bool converged = false;
  /// chi2/dof within RefinementOptions::misfit_limit.
  bool fits = true;
  std::string reason;  ///< why not identifiable or not converged
  /// Column-scaled condition number of the whitened Jacobian of all blocks
  /// (globals, window constants, angles), at the start or, once solved, at
  /// the solution.
  double condition_number = 0.0;
  std::map<std::string, RefinedParameter> parameters;  ///< empty unless identifiable
  std::vector<std::string> states;                     ///< the states that took part
  /// Those of `states` refined by their exact conditions (the others by rows).
  std::vector<std::string> exact_states;
  std::size_t samples = 0, residuals = 0, unknowns = 0;
  /// Samples of the refined states' segments left out by boundary_margin.
  std::size_t boundary_samples_left_out = 0;
  int iterations = 0;
  /// Sum of squared whitened residuals at the solution (no loss) and its
  /// degrees of freedom; when chi2 is beyond its 3-sigma range the noise
  /// model is too optimistic and the stds are scaled by sqrt(chi2 / dof).
  double chi2 = 0.0, dof = 0.0, std_scale = 1.0;
  /// With tilts: how many times the problem was solved, relinearised at the
  /// angles found (0 for the rigid model).
  int tilt_rounds = 0;
  std::vector<std::string> notes;
};

/// The pose noise's covariance at sample `sample` of input `input`: 6 x 6,
/// position (m) then world-frame rotation vector (rad), the parametrisation
/// of pose_sensitive_rows (segment/state_rows.hpp). For encoder noise through
/// an arm it is J diag(sigma^2) J^T (robot/joint_noise.hpp): anisotropic,
/// varying along the trajectory, position and orientation correlated.
using PoseCovarianceAt =
    std::function<Eigen::Matrix<double, 6, 6>(std::size_t input, std::size_t sample)>;

/// Refines `start` (the two-pass result of the same states, poses and
/// segments) with isotropic pose noise. Throws std::invalid_argument when the
/// noise model is zero.
RefinementResult refine(const std::vector<StateModel>& states,
                        const std::vector<std::vector<PoseMatrix>>& poses,
                        const EstimationResult& start, const PoseNoise& noise,
                        const RefinementOptions& options);

/// The same with a covariance per sample. Throws std::invalid_argument when a
/// covariance is not finite, or every one is zero.
RefinementResult refine(const std::vector<StateModel>& states,
                        const std::vector<std::vector<PoseMatrix>>& poses,
                        const EstimationResult& start, const PoseCovarianceAt& noise,
                        const RefinementOptions& options);

}  // namespace contactid
