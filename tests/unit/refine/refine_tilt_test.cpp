// The relaxed assumptions (the paper's 3 and 4): the peg's axis tilted in the
// grasp and the hole's axis and surface tilted, refined with the rest. The
// simulator's tilts and the refinement's are the same convention, checked
// first; then exact recovery, honest stds over seeds beside the rigid
// model's bias, and a tilt the data cannot pin falling back with a note.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/refine/tilt_search.hpp"
#include "refine_support.hpp"
#include "tilt_model.hpp"

namespace contactid::test {
namespace {

using refinement::kTiltNames;

sim::SimConfig tilted_config(double grasp_x_deg, double grasp_y_deg, double hole_x_deg,
                             double hole_y_deg, bool noisy, std::uint64_t seed = 1) {
  sim::SimConfig c;
  // 0.05 mm and 0.05 deg (the noise model's default_noise()), or 1e-4 of it.
  c.position_noise = (noisy ? 1.0 : 1e-4) * 0.05e-3;
  c.orientation_noise = (noisy ? 1.0 : 1e-4) * 0.05 * sim::kDeg;
  c.seed = seed;
  c.insertions = 3;  // three headings: the hole's circle is pinned
  c.grasp_tilt_x = grasp_x_deg * sim::kDeg;
  c.grasp_tilt_y = grasp_y_deg * sim::kDeg;
  c.hole_tilt_x = hole_x_deg * sim::kDeg;
  c.hole_tilt_y = hole_y_deg * sim::kDeg;
  return c;
}

std::vector<std::string> tilted_parameters() {
  std::vector<std::string> names = peg_parameters();
  names.insert(names.end(), kTiltNames.begin(), kTiltNames.end());
  return names;
}

// As contactid-estimate runs it: the example task's states, estimation
// options (its plausibility bounds reject a state whose rigid first pass goes
// wrong under a tilt, rather than put its rim points into the circle) and
// refinement options.
RefinementResult refine_tilted_run(const sim::SimResult& sim, const PoseNoise& noise, bool tilts,
                                   double max_tilt_std = 0.01745) {
  const TaskConfig& task = example_task();
  const std::vector<StateModel> states = task_states(task);
  std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  const EstimationResult start = estimate_segments(
      states, poses, segments_from_labels({sim.trajectory}), estimation_options(task));
  RefinementOptions options = refinement_options(task);
  options.grasp_tilt = options.environment_tilt = tilts;
  options.tilt_pivot = {"hole_center_x", "hole_center_y", "surface_height"};
  options.max_tilt_std = max_tilt_std;
  return refine(states, poses, start, noise, options);
}

TEST(RefineTilt, TheRefinementUndoesTheSimulatorsTilts) {
  // The contact models see R_e^T R R_g, c + R_e^T (p - c): the upright
  // simulation's poses exactly.
  const sim::SimResult upright = sim::simulate(tilted_config(0, 0, 0, 0, false));
  const sim::SimResult tilted = sim::simulate(tilted_config(1.0, -0.5, 2.0, 1.5, false));
  const std::array<double, 4> angles = {1.0 * sim::kDeg, -0.5 * sim::kDeg, 2.0 * sim::kDeg,
                                        1.5 * sim::kDeg};
  const sim::SimConfig c;
  const Eigen::Vector3d pivot(c.hole_center_x, c.hole_center_y, c.surface_height);
  const auto a = to_matrices(upright.exact), b = to_matrices(tilted.exact);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const PoseMatrix back = refinement::tilted_pose(b[i], angles, pivot);
    ASSERT_LT((back.R() - a[i].R()).norm(), 1e-12) << i;
    ASSERT_LT((back.p() - a[i].p()).norm(), 1e-12) << i;
  }
  // No tilt: the measured pose itself, to the bit.
  const PoseMatrix same = refinement::tilted_pose(b[7], {}, pivot);
  EXPECT_EQ(same.rotation, b[7].rotation);
  EXPECT_EQ(same.position, b[7].position);
}

TEST(RefineTilt, ExactDataGivesTheTiltsAndTheGeometry) {
  // The tilt model itself, apart from the start: exact poses with a 1 deg
  // grasp tilt and a 2 deg hole tilt, refined from the two-pass result of the
  // same insertion untilted (the rigid two-pass of tilted exact data has no
  // circle: every misfit is infinitely significant there).
  sim::SimConfig c = tilted_config(1.0, -0.5, 2.0, 1.0, false);
  c.position_noise = c.orientation_noise = 0.0;
  const sim::SimResult tilted = sim::simulate(c);
  c.grasp_tilt_x = c.grasp_tilt_y = c.hole_tilt_x = c.hole_tilt_y = 0.0;
  const sim::SimResult upright = sim::simulate(c);
  const TaskConfig& task = example_task();
  const std::vector<StateModel> states = task_states(task);
  const EstimationResult start =
      estimate_segments(states, {to_matrices(upright.trajectory)},
                        segments_from_labels({upright.trajectory}), estimation_options(task));
  ASSERT_TRUE(start.circle);
  RefinementOptions options = refinement_options(task);
  options.grasp_tilt = options.environment_tilt = true;
  options.tilt_pivot = {"hole_center_x", "hole_center_y", "surface_height"};
  // As RefineExact: a noise model that only weights the rows.
  const PoseNoise noise = small_noise();
  const RefinementResult r =
      refine(states, {to_matrices(tilted.trajectory)}, start, noise, options);
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.tilt_rounds, 2);
  for (const auto& name : tilted_parameters()) {
    ASSERT_TRUE(r.parameters.count(name)) << name;
    const RefinedParameter& p = r.parameters.at(name);
    EXPECT_NEAR(p.value, truth(tilted, name), 1e-9) << name;
    // Ceres' covariance (autodiff through the tilt columns) and the
    // from-scratch bound (analytic ones) agree: the columns' signs match.
    EXPECT_NEAR(p.std / p.crlb_std, 1.0, 1e-4) << name;
  }
}

TEST(RefineTilt, OverSeedsTheTiltsAreRecoveredWithinTheirStdAndTheRigidBiasGoes) {
  // 1 deg of grasp tilt (seeds 1-4) or 0.3 deg of hole tilt (5-8) at the
  // default noise, all four angles free: the rigid model is off by several
  // stds or does not fit; the relaxed one recovers every parameter.
  constexpr int kSeeds = 8;
  int rigid_biased = 0, within = 0, total = 0;
  double sum_sq = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const bool grasp = seed <= kSeeds / 2;
    const sim::SimResult sim =
        sim::simulate(tilted_config(0.0, grasp ? 1.0 : 0.0, grasp ? 0.0 : 0.3, 0.0, true, seed));
    const RefinementResult rigid = refine_tilted_run(sim, default_noise(), false);
    const RefinementResult relaxed = refine_tilted_run(sim, default_noise(), true);
    ASSERT_TRUE(relaxed.identifiable) << seed << ": " << relaxed.reason;
    EXPECT_TRUE(relaxed.fits) << seed;
    double worst_rigid = 0.0;
    if (rigid.identifiable)
      for (const auto& name : peg_parameters())
        if (rigid.parameters.count(name)) {
          const RefinedParameter& p = rigid.parameters.at(name);
          worst_rigid = std::max(worst_rigid, std::abs(p.value - truth(sim, name)) / p.std);
        }
    rigid_biased += !rigid.identifiable || !rigid.fits || worst_rigid > 5.0;
    for (const auto& name : tilted_parameters()) {
      ASSERT_TRUE(relaxed.parameters.count(name))
          << seed << " " << name << ": " << (relaxed.notes.empty() ? "" : relaxed.notes[0]);
      const RefinedParameter& p = relaxed.parameters.at(name);
      const double z = (p.value - truth(sim, name)) / p.std;
      within += std::abs(z) < 3.0;
      sum_sq += z * z;
      ++total;
    }
  }
  EXPECT_EQ(rigid_biased, kSeeds);
  EXPECT_GE(within, total - 1) << within << " of " << total << " within 3 std";
  // Honest stds: the normalised errors' RMS near 1 (0.7-1.3 for 80 of them).
  const double rms = std::sqrt(sum_sq / total);
  EXPECT_GT(rms, 0.7) << rms;
  EXPECT_LT(rms, 1.3) << rms;
}

// Both tilts free, the start where the tilt search leaves it: the labels'
// segmentation and two-pass estimate of the poses untilted at the true
// angles (about the true hole centre), the refinement started at those
// angles, on the tilted poses.
RefinementResult refine_from_the_tilts(const sim::SimResult& sim, bool instruments) {
  const TaskConfig& task = example_task();
  const std::vector<StateModel> states = task_states(task);
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  std::array<double, 4> angles{};
  for (std::size_t k = 0; k < 4; ++k) angles[k] = truth(sim, kTiltNames[k]);
  const Eigen::Vector3d pivot(truth(sim, "hole_center_x"), truth(sim, "hole_center_y"),
                              truth(sim, "surface_height"));
  const EstimationResult start =
      estimate_segments(states, untilted_poses(poses, angles, pivot),
                        segments_from_labels({sim.trajectory}), estimation_options(task));
  RefinementOptions options = refinement_options(task);
  options.grasp_tilt = options.environment_tilt = true;
  options.tilt_pivot = {"hole_center_x", "hole_center_y", "surface_height"};
  options.initial_tilt = angles;
  options.instruments = instruments;
  return refine(states, poses, start, default_noise(), options);
}

// Mean and the std of the mean of a sample.
std::pair<double, double> mean_and_its_std(const std::vector<double>& v) {
  double mean = 0.0, sq = 0.0;
  for (const double x : v) mean += x / static_cast<double>(v.size());
  for (const double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()))};
}

TEST(RefineTilt, WithBothTiltsFreeTheInstrumentsLeaveLengthAndHeightUnshifted) {
  // A hole tilt of 2 deg and a grasp tilt of 1.5 deg, their directions
  // turning from seed to seed, at the default noise. With both tilts free
  // the weighted least squares put peg_length and surface_height off in
  // opposite directions on average (twenty logs of
  // scripts/tilt_search_accuracy.py: -0.40 and +0.40 std); the tilts'
  // columns need their instruments too (TiltColumn::dA_instrument), and with
  // them the shift goes (-0.06, +0.06 there). Bars: the instrumented answer
  // is taken in every run (without the tilts' instruments it is not: the
  // problem is not instrumentable), its mean error / std of L and h is
  // within 3 / sqrt(seeds) of zero, and it moved from the least squares in
  // the direction of that shift by more than 3 of the paired difference's
  // own std of the mean (measured: L -0.30 +- 0.02, h +0.31 +- 0.02).
  // The sanitizer pass runs three seeds, for the code paths and the
  // per-run bars (40 took it past 20 minutes); the bars over the seeds are
  // the release pass's.
  const int kSeeds = test::for_this_build(40, 3);
  const std::vector<std::string> names = tilted_parameters();
  std::map<std::string, double> mean_iv, mean_ls;
  std::vector<double> moved_length, moved_height;  // least squares minus instrumented
  double sum_sq = 0.0;
  int instrumented = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const double a = 2.0 * M_PI * seed / kSeeds, b = a + 2.0;
    const sim::SimResult sim = sim::simulate(
        tilted_config(1.5 * std::cos(b), 1.5 * std::sin(b), 2.0 * std::cos(a), 2.0 * std::sin(a),
                      true, static_cast<std::uint64_t>(200 + seed)));
    const RefinementResult iv = refine_from_the_tilts(sim, true);
    const RefinementResult ls = refine_from_the_tilts(sim, false);
    ASSERT_TRUE(iv.identifiable && ls.identifiable) << seed << ": " << iv.reason << ls.reason;
    EXPECT_TRUE(iv.fits) << seed;
    for (const std::string& note : iv.notes)
      instrumented += note.rfind("instrumented (the neighbours' rows", 0) == 0;
    std::map<std::string, double> z_iv, z_ls;
    for (const std::string& name : names) {
      ASSERT_TRUE(iv.parameters.count(name) && ls.parameters.count(name)) << seed << " " << name;
      const RefinedParameter& p = iv.parameters.at(name);
      const RefinedParameter& q = ls.parameters.at(name);
      z_iv[name] = (p.value - truth(sim, name)) / p.std;
      z_ls[name] = (q.value - truth(sim, name)) / q.std;
      mean_iv[name] += z_iv[name] / kSeeds;
      mean_ls[name] += z_ls[name] / kSeeds;
      sum_sq += z_iv[name] * z_iv[name];
    }
    moved_length.push_back(z_ls["peg_length"] - z_iv["peg_length"]);
    moved_height.push_back(z_ls["surface_height"] - z_iv["surface_height"]);
  }
  EXPECT_EQ(instrumented, kSeeds);
  if (test::kSanitizedBuild) return;
  for (const std::string& name : names)
    std::printf("%-20s mean error / std: instrumented %+.2f, least squares %+.2f\n", name.c_str(),
                mean_iv[name], mean_ls[name]);
  const auto [length, length_std] = mean_and_its_std(moved_length);
  const auto [height, height_std] = mean_and_its_std(moved_height);
  std::printf(
      "least squares minus instrumented (in std): peg_length %+.3f +- %.3f, "
      "surface_height %+.3f +- %.3f\n",
      length, length_std, height, height_std);
  EXPECT_LT(length, -3.0 * length_std);
  EXPECT_GT(height, 3.0 * height_std);
  for (const char* name : {"peg_length", "surface_height"})
    EXPECT_LT(std::abs(mean_iv[name]), 3.0 / std::sqrt(kSeeds)) << name;
  const double rms = std::sqrt(sum_sq / (kSeeds * static_cast<double>(names.size())));
  EXPECT_GT(rms, 0.85) << rms;
  EXPECT_LT(rms, 1.2) << rms;
}

TEST(RefineTilt, ATiltTheDataCannotPinIsDroppedWithANote) {
  // A Cramér-Rao limit below what any run reaches: both tilts, then each
  // alone, are refused, and the rigid model is refined, saying why.
  const sim::SimResult sim = sim::simulate(tilted_config(0, 0, 0, 0, true));
  const RefinementResult r = refine_tilted_run(sim, default_noise(), true, 1e-9);
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_EQ(r.tilt_rounds, 0);
  for (const auto& name : kTiltNames) EXPECT_FALSE(r.parameters.count(name)) << name;
  ASSERT_GE(r.notes.size(), 3u);
  EXPECT_NE(r.notes[0].find("refined without the grasp and environment tilt: grasp_tilt_x not "
                            "identifiable: Cramér-Rao std"),
            std::string::npos)
      << r.notes[0];
  EXPECT_NE(r.notes[1].find("without the grasp tilt"), std::string::npos) << r.notes[1];
  EXPECT_NE(r.notes[2].find("without the environment tilt"), std::string::npos) << r.notes[2];
}

}  // namespace
}  // namespace contactid::test
