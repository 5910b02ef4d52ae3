// A start for the tilts that the rigid pipeline cannot give. The
// tilted refinement (refinement.hpp) starts from the rigid two-pass result,
// which holds only while the tilt is a fraction of a degree: beyond that the
// surface contact's plane, seen untilted, slopes by the tilt times the slide
// length (0.7 mm over 20 mm at 2 deg, ten times the noise), the segmentation
// loses the contact states, and no circle comes out; a grasp tilt of 2 deg
// spoils c23's first pass, and again no circle. So the search undoes each
// tilt of a grid from the poses, segments and estimates the untilted
// poses rigidly, and keeps the cell whose rigid model fits (a circle, chi2/dof
// within the misfit limit) with the likeliest segmentation (the whole grid
// again at half the step when none fits); halving the step about the best
// cell narrows it. From that cell the tilted refinement runs,
// the poses are segmented again at the angles it finds, and so on until the
// segmentation settles; the refinement proper then starts there.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "contactid/refine/refinement.hpp"
#include "contactid/segment/segmentation.hpp"

namespace contactid {

struct TiltSearchOptions {
  double range = 0.0;  ///< radians: the grid covers [-range, range] in both angles
  double step = 0.0;   ///< radians: the coarse grid's spacing (halved once if no cell fits)
  int halvings = 2;    ///< rounds of a 3 x 3 grid at half the step about the best cell
  /// Which tilts to search: the grasp's first (the environment held
  /// upright), then the environment's (the grasp held at what was found).
  /// In that order because a grasp tilt absorbs part of a hole tilt (c2 and
  /// c23 see the peg's axis relative to the hole's), not the other way
  /// round: measured, with both tilted, the environment's grid first fitted
  /// at no cell in 3 of 4 runs, the grasp's first fitted in 4 of 4; the
  /// other order only when the grasp's first leads to nothing that fits
  /// (TiltSearchResult::environment_first). Then each pair's grid again with
  /// the other held (TiltSearchResult::alternations).
  bool environment = true;
  bool grasp = false;
};

/// One grid cell: the tilts undone, and how the rigid pipeline fared on the
/// untilted poses.
struct TiltCell {
  std::array<double, 4> angles{};  ///< grasp x, y, environment x, y; radians
  double log_likelihood = 0.0;     ///< of the chosen segmentation; -inf when it failed
  double misfit = 0.0;             ///< rigid refinement's chi2/dof; NaN when it did not run
  bool plausible = false;  ///< the rigid model fits: circle, identifiable, within misfit_limit
  std::string failure;     ///< why not plausible
};

struct TiltSearchResult {
  bool found = false;  ///< every search asked for found a plausible cell
  /// Without `found`: why not. With it, when the tilted refinement does not
  /// fit from the start found (`refinement_fits` false): why not.
  std::string note;
  std::array<double, 4> angles{};  ///< the start: grasp x, y, environment x, y
  /// The environment tilt's pivot (the refinement's tilt_pivot point) in W.
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  /// With `found`: the segmentation and two-pass estimate of the poses with
  /// `angles` undone about `pivot` (untilted_poses), i.e. in the tilted
  /// environment's and grasp's own axes, where the rigid contact models
  /// hold: the start for refine() with RefinementOptions::initial_tilt =
  /// `angles`.
  SegmentationOutcome outcome;
  std::vector<TiltCell> cells;  ///< every cell tried, in the order tried, each once
  /// With both tilts searched: the rounds of searching each pair's grid
  /// again with the other held at its value, until neither moved, at most
  /// 2; 0 with one tilt.
  int alternations = 0;
  /// With both tilts searched: the grasp's grid first (the environment
  /// upright) found no cell that fits, or none from which the tilted
  /// refinement fits, and the environment's grid first did better.
  bool environment_first = false;
  /// After the grid: how many times the tilts were refined from the start
  /// and the poses segmented again at the refined angles (until the
  /// segmentation stopped changing, at most 6). `angles` and `pivot`
  /// are the last round's of the polish taken.
  int polish_rounds = 0;
  /// The polish is run with the decoder's lift-off as configured and, when
  /// that has one, without; each answer is segmented as configured and the
  /// one from which the tilted refinement fits, with the smaller chi2/dof,
  /// is taken. True when that is the one without. `outcome` is segmented as
  /// configured either way.
  bool polished_without_lift_off = false;
  /// With `found`: whether the tilted refinement, run from the start as the
  /// refinement proper will run it, fits (identifiable, converged, within
  /// the misfit limit).
  bool refinement_fits = false;
  /// The cell the polish taken started from.
  std::array<double, 4> start_cell{};
  /// With both tilts searched, when neither order's best cell led to a start
  /// from which the tilted refinement fits at the noise level: how many other
  /// plausible cells were polished (the smallest rigid misfit first, at most
  /// 3), and whether the start is one of theirs.
  int other_cells_polished = 0;
  bool from_other_cell = false;
};

/// The poses the rigid contact models see with the tilts undone:
/// (R_e^T R R_g, c + R_e^T (p - c)), c = `pivot` (refinement::tilted_pose).
std::vector<std::vector<PoseMatrix>> untilted_poses(
    const std::vector<std::vector<PoseMatrix>>& poses, const std::array<double, 4>& angles,
    const Eigen::Vector3d& pivot);

/// Searches the grid. `refinement` names the circle and the pivot
/// (tilt_pivot, needed for the environment) and gives the misfit limit; its
/// tilt flags are ignored (each cell is scored with the rigid model). Cells
/// run on setup.estimation.threads threads; the result is the same for any
/// number. Throws std::invalid_argument for a range or step that is not
/// positive and finite, no tilt to search, or an environment search without
/// a pivot.
TiltSearchResult search_tilt(const SegmentationSetup& setup,
                             const std::vector<std::vector<PoseMatrix>>& poses,
                             const RefinementOptions& refinement, const TiltSearchOptions& options);

}  // namespace contactid
