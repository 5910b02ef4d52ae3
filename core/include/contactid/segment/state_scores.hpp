// Per-sample evidence for one contact state along one input, from moving
// windows (DESIGN.md section 4). Two ways, selected in the task config:
//
// * likelihood (default): the state's rows are whitened by the covariance the
//   pose noise gives them, every window of `window` samples is fitted for the
//   unknowns that are not fixed (the window constants, and the global
//   parameters until they are known), and each sample is scored with its own
//   whitened residual e under the window that contains it and fits best
//   (smallest chi^2 per degree of freedom): a sample is judged by the most
//   favourable local explanation, so segment ends stay sharp. With a window
//   stride s > 1 only the starts 0, s, 2s, ... and the last are fitted, and
//   every choice above is made among those (docs/segmentation.md). The score is
//   the log-likelihood ratio of "in contact" (e ~ N(0, 1)) against
//   "unexplained" (e ~ N(0, kappa^2)), summed over the sample's rows:
//       sum_r [ log kappa - (1 - 1/kappa^2) min(e_r^2 m / (m - k), cap) / 2 ],
//   with m rows and k fitted unknowns in the window (the factor undoes the fit's
//   shrinking of the residuals) and e^2 capped so that a single outlier cannot
//   outweigh a segment. The free state scores 0.
// * paper: the mixed LS-TLS (or LS) fit of the window aligned on the sample;
//   the state is accepted when R^2 >= r2_threshold and the column-scaled
//   condition number <= condition_limit (Debus, Dupont & Howe, section 3.3),
//   scoring +log kappa per row when accepted and -log kappa per row when not.
#pragma once

#include <Eigen/Core>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/segment/pose_noise.hpp"
#include "contactid/segment/state_rows.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid {

struct ScoreSettings {
  std::size_t window = 30;
  /// likelihood method: the window starts 0, s, 2s, ... and the last are
  /// fitted, s = window_stride (>= 1, at most the window: a larger one is
  /// taken as the window, so that every sample is in a fitted window); 1 fits
  /// them all.
  std::size_t window_stride = 1;
  WindowAlignment alignment = WindowAlignment::centered;
  /// likelihood method: the whitened window fits and their R^2 by a moving
  /// window (each sample's rows reduced once, window::SlidingWindowQR);
  /// false: each window from its own rows, the reference the tests compare
  /// the moving window with (the same definitions, equal to rounding). The
  /// unweighted fits that place each sample's row covariance are each
  /// window's own either way (state_scores.cpp says why).
  bool incremental_windows = true;
  /// likelihood method: false gives the scores only, the windows'
  /// diagnostics (R^2, condition number, residual std, acceptance) left
  /// NaN and 0, and saves each window's condition number (an SVD) and R^2:
  /// the loop's start sums the scores of ~40 proposals per state and reads
  /// nothing else.
  bool window_diagnostics = true;
  double outlier_scale = 3.0;  ///< kappa: spread of unexplained residuals, in noise stds
  double residual_cap = 25.0;  ///< cap on e^2 per row
  // paper method
  double r2_threshold = 0.99;
  double condition_limit = 1e4;
  FitMethod estimator = FitMethod::tls;
};

/// The window aligned on each sample, as the paper reads it.
struct WindowDiagnostics {
  std::vector<double> r2;            ///< centred per row kind
  std::vector<double> condition;     ///< column-scaled
  std::vector<double> residual_std;  ///< likelihood: sqrt(chi^2 / dof), ~1 when the model holds;
                                     ///< paper: rms of the unweighted residual, m
  std::vector<unsigned char>
      accepted;  ///< paper: the acceptance test; likelihood: chi^2 test at 99.9%
};

struct StateScores {
  std::vector<double> score;  ///< per sample, log-likelihood ratio (see above)
  WindowDiagnostics windows;
};

/// Values held fixed while scoring, with their covariance by name pair
/// (missing pairs are 0): the rows' covariance then includes what the
/// values' own uncertainty does to them, A_f C_f A_f^T, so that an estimate
/// known to +-0.4 mm is not taken as exact.
struct FixedValues {
  std::map<std::string, double> values;
  std::map<std::string, std::map<std::string, double>> covariance;
};

/// What likelihood_scores reads from the poses alone, whatever the values
/// fixed or fitted: the state's rows, and each sample's rows with their pose
/// derivatives (the plugins' work, 7 contact_rows calls per contact and
/// sample). The loop's start scores ~40 proposals of each state on the same
/// stretches of the log (initial_globals), so it builds these once per
/// stretch and state instead of once per proposal.
struct PoseRowsForScoring {
  StateRows rows;
  std::vector<PoseSensitiveRows> sensitive;  ///< per sample; empty for a sample without rows
};
PoseRowsForScoring pose_rows_for_scoring(const StateModel& state,
                                         std::span<const PoseMatrix> poses);
/// About how many bytes pose_rows_for_scoring(state, poses) takes for
/// `samples` poses (every sample with its rows): callers keep one only when
/// it is small.
std::size_t pose_rows_bytes(const StateModel& state, std::size_t samples);

/// The unweighted fits that place each sample's row covariance
/// (likelihood_scores), in a form that serves any values of the unknowns
/// held fixed: per fitted window, the basic solutions of its rows in the free
/// columns for b and for each fixed column (window::basic_solutions), so
/// that the fit of b - A_f g is the first column minus the others times g.
/// They depend on the poses and on which unknowns are fixed, not on their
/// values: the loop's start scores ~40 proposals of each state, and its
/// rounds new values, with the same ones.
struct ReferenceFits {
  std::size_t samples = 0;
  std::vector<Eigen::Index> fixed_columns;  ///< into StateRows::unknowns
  std::vector<std::size_t> starts;          ///< the fitted window starts
  std::size_t window = 0;
  std::vector<Eigen::MatrixXd> solutions;  ///< per start: free x (1 + fixed)
};

/// The ReferenceFits of `rows` (state_rows of the poses) for the unknowns
/// named in `fixed` and the windows `settings` fits.
ReferenceFits reference_fits(const StateRows& rows, const FixedValues& fixed,
                             const ScoreSettings& settings);

/// Likelihood scores. Unknowns named in `fixed` take those values; the rest
/// are fitted per window. `precomputed`, if given, must be
/// pose_rows_for_scoring(state, poses): the scores are then the same to the bit.
/// `reference`, if given, must be of these poses: where it holds the fits of
/// the same fixed unknowns and windows it is used, otherwise they are
/// computed and stored there (callers that share one across threads build it
/// first with reference_fits). The scores are the same to the bit either way.
StateScores likelihood_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                              const FixedValues& fixed, const PoseNoise& noise,
                              const ScoreSettings& settings,
                              const PoseRowsForScoring* precomputed = nullptr,
                              ReferenceFits* reference = nullptr);

/// The paper's acceptance test per aligned window.
StateScores paper_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                         const ScoreSettings& settings);

/// First sample of the window aligned on sample i, for n samples (window <= n).
std::size_t aligned_window_start(std::size_t i, std::size_t n, std::size_t window,
                                 WindowAlignment alignment);

}  // namespace contactid
