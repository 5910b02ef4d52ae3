// The environment tilt search: a hole tilted by degrees, where the rigid
// pipeline loses the contact states and the circle, is found on a grid, and
// the tilted refinement started there recovers the tilt and the geometry.
#include "contactid/refine/tilt_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/agreement.hpp"
#include "noise_level.hpp"
#include "refine_support.hpp"
#include "tilt_model.hpp"

namespace contactid::test {
namespace {

sim::SimResult tilted(double grasp_x_deg, double grasp_y_deg, double hole_x_deg, double hole_y_deg,
                      std::uint64_t seed) {
  sim::SimConfig c;
  c.position_noise = 0.05e-3;
  c.orientation_noise = 0.05 * sim::kDeg;
  c.seed = seed;
  c.insertions = 3;
  c.grasp_tilt_x = grasp_x_deg * sim::kDeg;
  c.grasp_tilt_y = grasp_y_deg * sim::kDeg;
  c.hole_tilt_x = hole_x_deg * sim::kDeg;
  c.hole_tilt_y = hole_y_deg * sim::kDeg;
  return sim::simulate(c);
}

sim::SimResult tilted_hole(double x_deg, double y_deg, std::uint64_t seed) {
  return tilted(0.0, 0.0, x_deg, y_deg, seed);
}

TaskConfig tilt_task(bool environment = true, bool grasp = false) {
  TaskConfig task = example_task();
  task.estimation.refinement.environment_tilt = environment;
  task.estimation.refinement.grasp_tilt = grasp;
  return task;
}

// The rigid pipeline's answer fails: no circle, or a refinement that does
// not fit (or is off by more than 5 std somewhere).
bool rigid_pipeline_copes(const SegmentationSetup& setup,
                          const std::vector<std::vector<PoseMatrix>>& poses,
                          const RefinementOptions& options, const sim::SimResult& s) {
  const SegmentationOutcome rigid = segment_and_estimate(setup, poses);
  if (!rigid.estimate.parameters.count("hole_radius")) return false;
  RefinementOptions rigid_options = options;
  rigid_options.environment_tilt = rigid_options.grasp_tilt = false;
  const RefinementResult r =
      refine(setup.states, poses, rigid.estimate, rigid.noise, rigid_options);
  if (!r.identifiable || !r.fits) return false;
  for (const std::string& name : peg_parameters()) {
    const auto it = r.parameters.find(name);
    if (it == r.parameters.end() ||
        std::abs(it->second.value - truth(s, name)) > 5.0 * it->second.std)
      return false;
  }
  return true;
}

// The search's segmentation against the simulator's labels, over the
// samples labelled a contact state (issue 3's measure, bar 97%).
double contact_agreement(const TiltSearchResult& search, const sim::SimResult& s) {
  return compare_segmentations(search.outcome.states, {s.trajectory.labels})
      .fraction_over({"c1", "c2", "c23"});
}

// Every parameter of the peg and hole and the named angles within 3 std.
void expect_within_3_std(const RefinementResult& r, const sim::SimResult& s,
                         const std::vector<std::string>& angles) {
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.fits) << r.chi2 / r.dof;
  std::vector<std::string> names = peg_parameters();
  names.insert(names.end(), angles.begin(), angles.end());
  for (const std::string& name : names) {
    ASSERT_TRUE(r.parameters.count(name)) << name;
    const RefinedParameter& p = r.parameters.at(name);
    EXPECT_LT(std::abs(p.value - truth(s, name)), 3.0 * p.std)
        << name << ": " << p.value << " +- " << p.std << ", truth " << truth(s, name);
  }
}

SegmentationSetup setup_for(const TaskConfig& task) {
  EstimationOptions est = estimation_options(task);
  est.window = 0;
  est.threads = 2;
  return segmentation_setup(task, task_states(task), est);
}

TiltSearchOptions grid(double range_deg, double step_deg) {
  TiltSearchOptions o;
  o.range = range_deg * sim::kDeg;
  o.step = step_deg * sim::kDeg;
  return o;
}

TEST(TiltSearch, UntiltingAboutAnotherPivotOnlyTranslates) {
  // Why any pivot serves for scoring the cells: (R_e^T R, a + R_e^T (p - a))
  // and the same about b differ by (I - R_e^T)(a - b) in position only.
  const sim::SimResult s = tilted_hole(2.0, -1.0, 3);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const Eigen::Vector3d a(0.3, 0.05, 0.05), b(0.1, -0.2, 0.4);
  const double x = 2.0 * sim::kDeg, y = -1.0 * sim::kDeg;
  const auto pa = untilted_poses(poses, {0.0, 0.0, x, y}, a),
             pb = untilted_poses(poses, {0.0, 0.0, x, y}, b);
  const Eigen::Vector3d shift =
      (Eigen::Matrix3d::Identity() - refinement::tilt_rotation(x, y).transpose()) * (a - b);
  ASSERT_GT(shift.norm(), 1e-3);
  for (std::size_t i = 0; i < poses[0].size(); i += 37) {
    EXPECT_LT((pa[0][i].R() - pb[0][i].R()).norm(), 1e-14) << i;
    EXPECT_LT((pa[0][i].p() - pb[0][i].p() - shift).norm(), 1e-14) << i;
  }
}

// Each cell is a whole pipeline run, some 35 times slower under the
// sanitizers (build_budget.hpp): there this test searches a 3 x 3 grid for a
// tilt on it, which goes through every part of the search (cells, pivot,
// polish) in a few minutes; the release pass holds the bars.
TEST(TiltSearch, FindsAHoleTiltOfTwoDegreesAndTheRefinementRecoversEverything) {
  // 1.8 and -1.1 deg: off the coarse 1 deg grid and off its halvings.
  const sim::SimResult s = tilted_hole(for_this_build(1.8, 1.0), for_this_build(-1.1, 0.0), 5);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task();
  const SegmentationSetup setup = setup_for(task);
  RefinementOptions options = refinement_options(task);

  EXPECT_FALSE(rigid_pipeline_copes(setup, poses, options, s))
      << "the rigid pipeline copes with a 2 deg tilt: the search is moot";

  TiltSearchOptions g = for_this_build(grid(2.0, 1.0), grid(1.0, 1.0));
  g.halvings = for_this_build(2, 0);
  const TiltSearchResult search = search_tilt(setup, poses, options, g);
  ASSERT_TRUE(search.found) << search.note;
  EXPECT_EQ(search.cells.size(), for_this_build(25u + 8u + 8u, 9u));
  EXPECT_GE(contact_agreement(search, s), 0.97);
  // Within the last step (0.25 deg) of the truth (after the polish these
  // are refined angles, closer still).
  EXPECT_LE(std::abs(search.angles[2] - truth(s, "environment_tilt_x")), 0.25 * sim::kDeg);
  EXPECT_LE(std::abs(search.angles[3] - truth(s, "environment_tilt_y")), 0.25 * sim::kDeg);
  EXPECT_TRUE(search.outcome.estimate.circle);

  EXPECT_EQ(search.angles[0], 0.0);
  EXPECT_EQ(search.angles[1], 0.0);
  EXPECT_GE(search.polish_rounds, 1);
  options.initial_tilt = search.angles;
  const RefinementResult r =
      refine(setup.states, poses, search.outcome.estimate, search.outcome.noise, options);
  expect_within_3_std(r, s, {"environment_tilt_x", "environment_tilt_y"});
}

TEST(TiltSearch, FindsAGraspTiltOfTwoDegreesAndTheRefinementRecoversEverything) {
  // 2 deg of grasp tilt: the rigid first pass of c23 goes wrong, and there
  // is no circle; the grasp's grid gives one. The same code as the hole's
  // but for the angles' index: not repeated under the sanitizers.
  if (kSanitizedBuild) GTEST_SKIP() << "41 pipeline runs; the hole's search covers the code";
  const sim::SimResult s = tilted(1.7, -1.2, 0.0, 0.0, 9);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task(false, true);
  const SegmentationSetup setup = setup_for(task);
  RefinementOptions options = refinement_options(task);
  EXPECT_FALSE(rigid_pipeline_copes(setup, poses, options, s));

  TiltSearchOptions g = grid(2.0, 1.0);
  g.environment = false;
  g.grasp = true;
  const TiltSearchResult search = search_tilt(setup, poses, options, g);
  ASSERT_TRUE(search.found) << search.note;
  EXPECT_EQ(search.angles[2], 0.0);
  EXPECT_EQ(search.angles[3], 0.0);
  EXPECT_GE(contact_agreement(search, s), 0.97);
  EXPECT_LE(std::abs(search.angles[0] - truth(s, "grasp_tilt_x")), 0.25 * sim::kDeg);
  EXPECT_LE(std::abs(search.angles[1] - truth(s, "grasp_tilt_y")), 0.25 * sim::kDeg);
  EXPECT_TRUE(search.outcome.estimate.circle);
  options.initial_tilt = search.angles;
  const RefinementResult r =
      refine(setup.states, poses, search.outcome.estimate, search.outcome.noise, options);
  expect_within_3_std(r, s, {"grasp_tilt_x", "grasp_tilt_y"});
}

TEST(TiltSearch, CellsAreSegmentedWithoutTheLiftOff) {
  // Grasp (-0.723, -1.522) deg, seed 111 (scripts/tilt_search_accuracy.py):
  // with the decoder's lift-off in the cells' segmentations, no cell near
  // this tilt gave a rigid model that fits, and the search took one 3.4 deg
  // off whose segmentation determines nothing (contactid-estimate on that
  // log, and this test, tried). The cells are segmented without it, the
  // answer with it.
  if (kSanitizedBuild) GTEST_SKIP() << "65 pipeline runs; the hole's search covers the code";
  const sim::SimResult s = tilted(-0.7233628970052157, -1.5220286588280303, 0.0, 0.0, 111);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task(false, true);
  const SegmentationSetup setup = setup_for(task);
  ASSERT_FALSE(setup.network.may_lift_off.empty());  // the shipped task has it on
  RefinementOptions options = refinement_options(task);
  TiltSearchOptions g = grid(3.0, 1.0);
  g.environment = false;
  g.grasp = true;
  const TiltSearchResult search = search_tilt(setup, poses, options, g);
  ASSERT_TRUE(search.found) << search.note;
  EXPECT_GE(contact_agreement(search, s), 0.97);
  EXPECT_LE(std::abs(search.angles[0] - truth(s, "grasp_tilt_x")), 0.25 * sim::kDeg);
  EXPECT_LE(std::abs(search.angles[1] - truth(s, "grasp_tilt_y")), 0.25 * sim::kDeg);
  EXPECT_TRUE(search.outcome.estimate.circle);
}

// A log with both tilts and the example task with both refined, searched on
// the +-3 deg, 1 deg grid.
struct BothTiltCase {
  BothTiltCase(double grasp_x_deg, double grasp_y_deg, double hole_x_deg, double hole_y_deg,
               std::uint64_t seed)
      : s(tilted(grasp_x_deg, grasp_y_deg, hole_x_deg, hole_y_deg, seed)),
        poses{to_matrices(s.trajectory)},
        task(tilt_task(true, true)),
        setup(setup_for(task)),
        options(refinement_options(task)) {}

  TiltSearchResult search() const {
    TiltSearchOptions g = grid(3.0, 1.0);
    g.environment = g.grasp = true;
    return search_tilt(setup, poses, options, g);
  }

  sim::SimResult s;
  std::vector<std::vector<PoseMatrix>> poses;
  TaskConfig task;
  SegmentationSetup setup;
  RefinementOptions options;
};

const char* const kTiltNames[] = {"grasp_tilt_x", "grasp_tilt_y", "environment_tilt_x",
                                  "environment_tilt_y"};

// Every angle within 0.25 deg after a both-tilt search; the tilted
// refinement from there.
RefinementResult expect_tilts_found_and_refine(const TiltSearchResult& search,
                                               const sim::SimResult& s,
                                               const SegmentationSetup& setup,
                                               const std::vector<std::vector<PoseMatrix>>& poses,
                                               RefinementOptions options) {
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_LE(std::abs(search.angles[k] - truth(s, kTiltNames[k])), 0.25 * sim::kDeg)
        << kTiltNames[k];
  options.initial_tilt = search.angles;
  return refine(setup.states, poses, search.outcome.estimate, search.outcome.noise, options);
}

void expect_both_tilts_recovered(const TiltSearchResult& search, const sim::SimResult& s,
                                 const SegmentationSetup& setup,
                                 const std::vector<std::vector<PoseMatrix>>& poses,
                                 const RefinementOptions& options) {
  expect_within_3_std(expect_tilts_found_and_refine(search, s, setup, poses, options), s,
                      {kTiltNames[0], kTiltNames[1], kTiltNames[2], kTiltNames[3]});
}

// The search's answer came from the environment's grid first, with the
// contact states recovered.
void expect_taken_from_the_environments_grid_first(const TiltSearchResult& search,
                                                   const sim::SimResult& s) {
  EXPECT_TRUE(search.environment_first);
  EXPECT_GE(contact_agreement(search, s), 0.97);
}

TEST(TiltSearch, BothTiltsTogetherAreFoundBySearchingEachPairAgain) {
  // Grasp (-1.12, 1.29) deg and hole (2.13, 0.33) deg (scripts/tilt_search_accuracy.py,
  // seed 118): the grasp's grid, scored with the environment upright, takes a cell
  // 4.8 deg off that absorbs part of the hole tilt (grasp (1, -3) deg); the
  // environment's grid then finds the hole tilt, and the grasp's grid searched again
  // with the environment held there finds the grasp. Without that second search
  // (kMaxAlternations = 0) the polished start stays 3.4 deg off in the grasp and the
  // refinement does not fit (tried).
  if (kSanitizedBuild) GTEST_SKIP() << "about 260 pipeline runs; the hole's search covers the code";
  const BothTiltCase c(-1.12, 1.29, 2.13, 0.33, 118);
  const sim::SimResult& s = c.s;
  EXPECT_FALSE(rigid_pipeline_copes(c.setup, c.poses, c.options, s));

  const TiltSearchResult search = c.search();
  ASSERT_TRUE(search.found) << search.note;
  EXPECT_GE(search.alternations, 1);
  // The rounds' grids overlap (the environment's grid holds the grasp's best
  // cell, the second searches hold the first's): each cell is run once.
  for (std::size_t a = 0; a < search.cells.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) {
      double apart = 0.0;
      for (std::size_t k = 0; k < 4; ++k)
        apart = std::max(apart, std::abs(search.cells[a].angles[k] - search.cells[b].angles[k]));
      EXPECT_GT(apart, 1e-6) << "cells " << b << " and " << a;
    }
  EXPECT_GE(contact_agreement(search, s), 0.97);
  EXPECT_TRUE(search.outcome.estimate.circle);
  expect_both_tilts_recovered(search, s, c.setup, c.poses, c.options);
}

TEST(TiltSearch, WhenNoCellOfTheGraspsGridFitsTheEnvironmentsIsSearchedFirst) {
  // Grasp (1.50, 0.24) deg and a hole tilt of 2.85 deg, (-2.83, 0.37)
  // (scripts/tilt_search_accuracy.py, both-tilt seed 122): with the
  // environment upright no cell of the grasp's grid fits (185 cells), so the
  // environment's grid comes first, with the grasp upright, then the grasp's.
  // Without that order the search finds nothing (tried).
  if (kSanitizedBuild) GTEST_SKIP() << "about 300 pipeline runs; the hole's search covers the code";
  const BothTiltCase c(1.4987, 0.241, -2.8281, 0.3719, 122);
  const TiltSearchResult search = c.search();
  ASSERT_TRUE(search.found) << search.note;
  expect_taken_from_the_environments_grid_first(search, c.s);
  expect_both_tilts_recovered(search, c.s, c.setup, c.poses, c.options);
}

TEST(TiltSearch, WhenTheGraspsFirstEndsInAMisfitTheOtherOrderIsTaken) {
  // Grasp (-0.29, -1.01) deg and hole (1.00, 1.05) deg (scripts/tilt_search_accuracy.py,
  // both-tilt seed 123): the grasp's grid first finds plausible cells, but the
  // polish from them ends in a tilted refinement that does not fit (chi2/dof
  // 36.6, agreement 85%); the search in the other order leads to the tilts.
  // Without it the angles stay degrees off (tried).
  if (kSanitizedBuild) GTEST_SKIP() << "about 440 pipeline runs; the hole's search covers the code";
  const BothTiltCase c(-0.2948, -1.0066, 0.9986, 1.0501, 123);
  const TiltSearchResult search = c.search();
  ASSERT_TRUE(search.found) << search.note;
  expect_taken_from_the_environments_grid_first(search, c.s);
  const RefinementResult r =
      expect_tilts_found_and_refine(search, c.s, c.setup, c.poses, c.options);
  EXPECT_TRUE(r.fits) << r.chi2 / r.dof;
}

TEST(TiltSearch, APolishFromACellDegreesOffGoesOnUntilTheSegmentationSettles) {
  // Grasp (-1.59, 0.02) deg and hole (-1.48, 1.10) deg (scripts/tilt_search_accuracy.py,
  // both-tilt seed 119): the grasp's grid first ends at a cell 2 deg off in
  // the hole tilt. Refined with the tilts' instruments, the polish from there
  // moves the angles part of the way each round; after 3 rounds the
  // refinement from the last segmentation reaches the tilts, but that
  // segmentation, made at the third round's angles, is 38% right (tried).
  // With the rounds going on until the segmentation settles, it is right.
  // (Refined by least squares, this cell's polish ended 2 deg off at chi2/dof
  // 2.58, and the noise-level trigger, below, sent the search to the other
  // order.)
  if (kSanitizedBuild) GTEST_SKIP() << "about 390 pipeline runs; the hole's search covers the code";
  const BothTiltCase c(-1.5856, 0.0154, -1.4838, 1.0956, 119);
  const TiltSearchResult search = c.search();
  ASSERT_TRUE(search.found) << search.note;
  EXPECT_GT(search.polish_rounds, 3);
  EXPECT_TRUE(search.refinement_fits) << search.note;
  EXPECT_GE(contact_agreement(search, c.s), 0.97);
  expect_both_tilts_recovered(search, c.s, c.setup, c.poses, c.options);
}

TEST(TiltSearch, TheNoiseLevelIsFiveStdOfChiSquareAboveItsDof) {
  // chi2/dof 2.58 over 1542 dof, both-tilt seed 119's wrong answer with least
  // squares, is 44 of chi2's std above the dof: not at the noise level,
  // though within the misfit limit 4; the right answers' 0.94-1.02 over
  // ~2680 dof are. The edge: 1 + 5 sqrt(2 / dof).
  EXPECT_FALSE(refinement::at_noise_level(2.58, 1542.0));
  EXPECT_TRUE(refinement::at_noise_level(0.94, 2679.0));
  EXPECT_TRUE(refinement::at_noise_level(1.02, 2689.0));
  const double edge = 1.0 + 5.0 * std::sqrt(2.0 / 1800.0);
  EXPECT_TRUE(refinement::at_noise_level(edge - 1e-9, 1800.0));
  EXPECT_FALSE(refinement::at_noise_level(edge + 1e-9, 1800.0));
  EXPECT_FALSE(refinement::at_noise_level(std::numeric_limits<double>::infinity(), 1800.0));
  EXPECT_FALSE(refinement::at_noise_level(std::numeric_limits<double>::quiet_NaN(), 1800.0));
  EXPECT_FALSE(refinement::at_noise_level(1.0, 0.0));
}

TEST(TiltSearch, WhenNeitherOrdersBestCellLeadsToAFitOtherPlausibleCellsArePolished) {
  // Grasp (-0.59, 1.56) deg and hole (-1.95, -0.77) deg (scripts/tilt_search_accuracy.py,
  // both-tilt seed 127): the grasp's grid first ends at its likeliest
  // plausible cell, grasp (-0.5, -3.5) deg, whose polish ends where every
  // state's two-pass estimate has a negative peg radius (nothing to refine);
  // the environment's grid first finds no plausible cell. The plausible cell
  // of the smallest rigid misfit, grasp (0, 1) deg, leads to the tilts.
  // Without it, on the script's log, the search's start had no values (RESULT.json).
  if (kSanitizedBuild) GTEST_SKIP() << "about 440 pipeline runs; the hole's search covers the code";
  const BothTiltCase c(-0.591465, 1.561489, -1.945394, -0.767354, 127);
  const TiltSearchResult search = c.search();
  ASSERT_TRUE(search.found) << search.note;
  EXPECT_TRUE(search.from_other_cell);
  EXPECT_GE(search.other_cells_polished, 1);
  EXPECT_TRUE(search.refinement_fits) << search.note;
  EXPECT_TRUE(search.note.empty()) << search.note;
  bool a_plausible_cell = false;
  for (const TiltCell& cell : search.cells)
    a_plausible_cell = a_plausible_cell || (cell.plausible && cell.angles == search.start_cell);
  EXPECT_TRUE(a_plausible_cell);
  expect_both_tilts_recovered(search, c.s, c.setup, c.poses, c.options);
}

TEST(TiltSearch, AStartInTiltedAxesStaysThereWhenTheTiltIsDropped) {
  // The start a search gives (two-pass in the tilted axes, initial_tilt at
  // the tilt), with a Cramér-Rao limit no run meets: the environment tilt is
  // dropped, and the rigid model is refined in the tilted axes, not in W's.
  const sim::SimResult s = tilted_hole(2.0, -1.0, 11);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task();
  const std::array<double, 4> angles = {0.0, 0.0, truth(s, "environment_tilt_x"),
                                        truth(s, "environment_tilt_y")};
  const Eigen::Vector3d pivot(truth(s, "hole_center_x"), truth(s, "hole_center_y"),
                              truth(s, "surface_height"));
  const EstimationResult start =
      estimate_segments(task_states(task), untilted_poses(poses, angles, pivot),
                        segments_from_labels({s.trajectory}), estimation_options(task));
  ASSERT_TRUE(start.circle);
  RefinementOptions options = refinement_options(task);
  options.initial_tilt = angles;
  options.max_tilt_std = 1e-12;
  const RefinementResult r = refine(task_states(task), poses, start, default_noise(), options);
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_TRUE(r.fits) << r.chi2 / r.dof;
  EXPECT_FALSE(r.parameters.count("environment_tilt_x"));
  ASSERT_FALSE(r.notes.empty());
  bool held = false;
  for (const std::string& note : r.notes)
    held = held || note.find("the environment tilt is held at its start") != std::string::npos;
  EXPECT_TRUE(held);
  for (const std::string& name : peg_parameters()) {
    ASSERT_TRUE(r.parameters.count(name)) << name;
    const RefinedParameter& p = r.parameters.at(name);
    EXPECT_LT(std::abs(p.value - truth(s, name)), 3.0 * p.std) << name;
  }
}

TEST(TiltSearch, AGridThatMissesTheTiltSaysSo) {
  // 3 deg of tilt, a grid of +-0.5 deg: no cell's rigid model fits, at the
  // step (9 cells) nor at half of it (16 more).
  if (kSanitizedBuild) GTEST_SKIP() << "25 pipeline runs; the hole's search covers the code";
  const sim::SimResult s = tilted_hole(3.0, 0.0, 7);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task();
  TiltSearchOptions coarse = grid(0.5, 0.5);
  coarse.halvings = 0;
  const TiltSearchResult search =
      search_tilt(setup_for(task), poses, refinement_options(task), coarse);
  EXPECT_FALSE(search.found);
  EXPECT_EQ(search.cells.size(), 9u + 16u);
  EXPECT_NE(search.note.find("no cell of the environment tilt's grid"), std::string::npos)
      << search.note;
  for (const TiltCell& c : search.cells) {
    EXPECT_FALSE(c.plausible);
    EXPECT_FALSE(c.failure.empty());
  }
}

TEST(TiltSearch, ABothTiltGridThatMissesSaysWhyInEachOrder) {
  // Both tilts on a grid of +-0.5 deg for 3 deg of hole tilt: the grasp's
  // grid first (9 cells and 16 at half the step) and the environment's first
  // (24 more, the upright cell run once) both find nothing, and the note
  // names both.
  if (kSanitizedBuild) GTEST_SKIP() << "49 pipeline runs; the hole's search covers the code";
  const sim::SimResult s = tilted_hole(3.0, 0.0, 7);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task(true, true);
  TiltSearchOptions coarse = grid(0.5, 0.5);
  coarse.halvings = 0;
  coarse.environment = coarse.grasp = true;
  const TiltSearchResult search =
      search_tilt(setup_for(task), poses, refinement_options(task), coarse);
  EXPECT_FALSE(search.found);
  EXPECT_FALSE(search.environment_first);
  EXPECT_EQ(search.cells.size(), 25u + 24u);
  const std::size_t grasp_first = search.note.find("the grasp's grid first: no cell of the grasp");
  const std::size_t environment_first =
      search.note.find("the environment's grid first: no cell of the environment");
  EXPECT_NE(grasp_first, std::string::npos) << search.note;
  EXPECT_NE(environment_first, std::string::npos) << search.note;
  EXPECT_LT(grasp_first, environment_first) << search.note;
}

TEST(TiltSearch, RefusesAGridWithoutExtentAndAMissingPivot) {
  const sim::SimResult s = tilted_hole(0.0, 0.0, 1);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const TaskConfig task = tilt_task();
  const SegmentationSetup setup = setup_for(task);
  EXPECT_THROW(search_tilt(setup, poses, refinement_options(task), grid(0.0, 1.0)),
               std::invalid_argument);
  EXPECT_THROW(search_tilt(setup, poses, refinement_options(task), grid(2.0, std::nan(""))),
               std::invalid_argument);
  TiltSearchOptions nothing = grid(2.0, 1.0);
  nothing.environment = false;
  EXPECT_THROW(search_tilt(setup, poses, refinement_options(task), nothing), std::invalid_argument);
  RefinementOptions no_pivot = refinement_options(task);
  no_pivot.tilt_pivot = {};
  EXPECT_THROW(search_tilt(setup, poses, no_pivot, grid(2.0, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace contactid::test
