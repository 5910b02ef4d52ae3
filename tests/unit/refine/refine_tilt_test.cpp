// The relaxed assumptions (the paper's 3 and 4): the peg's axis tilted in the
// grasp and the hole's axis and surface tilted, refined with the rest. The
// simulator's tilts and the refinement's are the same convention, checked
// first; then exact recovery, honest stds over seeds beside the rigid
// model's bias, and a tilt the data cannot pin falling back with a note.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "contactid/estimate/task_options.hpp"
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
