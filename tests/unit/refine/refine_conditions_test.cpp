// The refinement by the contacts' exact conditions
// (RefinementOptions::exact_conditions) on insertions whose rim contact is a
// true tangency (the simulator's exact_rim_tangency): it recovers every
// parameter, the hole included, from one insertion from one heading, where
// the rows (a rim point per segment) cannot place the circle.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "build_budget.hpp"
#include "refine_support.hpp"

namespace contactid::test {
namespace {

// One insertion from one heading whose c2 swings the heading by +-5 deg
// (the default) and lets the rim contact slide 0.4 mm along the rim. Without
// the slide the contact stays at one rim point, where the rim runs across
// the approach: the centre's coordinate across it then enters the
// conditions only at second order (its Cramér-Rao std is ~1e5 times the
// others'), as DESIGN.md section 3 has for a fixed heading.
sim::SimConfig one_heading(double position_noise, double orientation_noise) {
  sim::SimConfig c;
  c.exact_rim_tangency = true;
  c.rim_slip = 0.4e-3;
  c.insertions = 1;
  c.position_noise = position_noise;
  c.orientation_noise = orientation_noise;
  return c;
}

RefinementOptions exact_options() {
  RefinementOptions o = refinement_options();
  o.exact_conditions = true;
  return o;
}

TEST(RefineConditions, OnExactPosesOneHeadingRecoversEveryParameter) {
  const sim::SimResult sim = sim::simulate(one_heading(0.0, 0.0));
  EstimationResult start = estimate_labelled({sim.trajectory}, labelled_options());
  ASSERT_TRUE(start.circle);
  for (auto& [name, p] : start.parameters) p.value += 3e-4;
  start.circle->center += Eigen::Vector2d(3e-4, -3e-4);
  start.circle->radius += 3e-4;
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  const RefinementResult r = refine(tangent_states(), poses, start, small_noise(), exact_options());
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_TRUE(r.converged);
  for (const auto& name : peg_parameters()) {
    ASSERT_TRUE(r.parameters.count(name)) << name;
    EXPECT_NEAR(r.parameters.at(name).value, truth(sim, name), 1e-9) << name;
  }
  for (const auto& n : r.notes) ADD_FAILURE() << n;  // every state refined exactly, no fallback
  EXPECT_LT(r.condition_number, 1e4);
}

// The two-pass start on these data: the c2 rows (the contact on the peg's
// underside, at a rim point fixed over the segment) do not describe a side
// that stays tangent while the heading swings, and collapse to r ~ 0 (the
// axis pivoting on the rim point), which the two-pass would pick for r as
// its best-conditioned state. A plausibility bound (the task's `parameters`
// bounds) rejects that; the exact conditions still use the c2 samples.
EstimationOptions two_pass_options() {
  EstimationOptions o = labelled_options();
  o.bounds["peg_radius"] = {1e-3, 0.1};
  return o;
}

TEST(RefineConditions, NoisyOneHeadingPlacesTheHoleWithinItsStd) {
  // Over these 20 seeds: every |error| / std below 2.9, RMS of error / std
  // 0.71-1.26 per parameter, chi2/dof 0.82-1.11; the rows, on the same data,
  // put r 6.2 std off or more (50 seeds: docs/accuracy.md). The limits below
  // are guards a little above those figures.
  const int seeds = for_this_build(20, 2);
  std::map<std::string, double> sum_sq;
  for (int seed = 1; seed <= seeds; ++seed) {
    sim::SimConfig c = one_heading(0.05e-3, 0.05 * sim::kDeg);
    c.seed = static_cast<std::uint64_t>(seed);
    const sim::SimResult sim = sim::simulate(c);
    const EstimationResult start = estimate_labelled({sim.trajectory}, two_pass_options());
    const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
    const RefinementResult r =
        refine(tangent_states(), poses, start, default_noise(), exact_options());
    ASSERT_TRUE(r.identifiable) << "seed " << seed << ": " << r.reason;
    EXPECT_TRUE(r.fits) << "seed " << seed;
    EXPECT_NEAR(r.chi2 / r.dof, 1.0, 0.25) << "seed " << seed;
    for (const auto& name : peg_parameters()) {
      ASSERT_TRUE(r.parameters.count(name)) << name;
      const RefinedParameter& p = r.parameters.at(name);
      const double z = (p.value - truth(sim, name)) / p.std;
      EXPECT_LT(std::abs(z), 3.2) << "seed " << seed << " " << name;
      sum_sq[name] += z * z;
    }
    const RefinementResult rows =
        refine(tangent_states(), poses, start, default_noise(), refinement_options());
    ASSERT_TRUE(rows.parameters.count("peg_radius")) << rows.reason;
    const RefinedParameter& rows_r = rows.parameters.at("peg_radius");
    EXPECT_GT(std::abs(rows_r.value - truth(sim, "peg_radius")) / rows_r.std, 4.0)
        << "seed " << seed << ": the rows are not biased on these data";
    // Nor do they place the hole across the approach: the circle is left out
    // (condition number above the limit), or, on a seed or two near the
    // limit, kept with a std of millimetres (seed 7: 2.9 mm with the
    // boundary margin).
    if (rows.parameters.count("hole_center_y")) {
      EXPECT_GT(rows.parameters.at("hole_center_y").std,
                30.0 * r.parameters.at("hole_center_y").std)
          << "seed " << seed;
    }
  }
  if (kSanitizedBuild) return;
  for (const auto& [name, sq] : sum_sq) EXPECT_LT(std::sqrt(sq / seeds), 1.45) << name;
}

TEST(RefineConditions, WithTheTiltsItRefinesByRowsAndSaysSo) {
  // Not built: with a tilt free the refinement is by rows (the task check
  // refuses the pair; TaskRefinement.ExactConditionsAreNotCombinedWithTheTilts).
  sim::SimConfig c = one_heading(0.0, 0.0);
  c.insertions = 3;
  c.hole_tilt_x = 0.8 * sim::kDeg;
  const sim::SimResult sim = sim::simulate(c);
  const EstimationResult start = estimate_labelled({sim.trajectory}, two_pass_options());
  RefinementOptions o = exact_options();
  o.environment_tilt = true;
  o.tilt_pivot = {"hole_center_x", "hole_center_y", "surface_height"};
  const RefinementResult r =
      refine(tangent_states(), {to_matrices(sim.trajectory)}, start, small_noise(), o);
  EXPECT_TRUE(r.exact_states.empty());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_EQ(r.notes.front(),
            "the exact conditions are not combined with the tilts in this version: refined by "
            "rows");
}

TEST(RefineConditions, AC4SegmentTakesPartByItsExactConditionAlone) {
  // The exact insertion, then 60 samples of the tip rim resting on the hole
  // rim while the peg rocks (built as contact 4, not by the simulator).
  // Contact 4 has no rows: the two passes skip it, the refinement uses it.
  const sim::SimConfig c = one_heading(0.0, 0.0);
  const sim::SimResult sim = sim::simulate(c);
  std::vector<PoseMatrix> poses = to_matrices(sim.trajectory);
  const double period = poses[1].t - poses[0].t;
  const std::size_t first = poses.size();
  for (int k = 0; k < 60; ++k) {
    const double x = k / 59.0;
    const double heading = 0.1 * x;
    PoseMatrix pose = tip_rim_on_rim(c, heading, 0.25 + 0.05 * std::sin(6.0 * x), -2.95 + 0.1 * x,
                                     heading + M_PI - 0.6 + 0.1 * x);
    ASSERT_NEAR(farthest_crossing(c, pose), c.hole_radius, 1e-12) << k;  // a possible contact
    pose.t = poses.back().t + period;
    poses.push_back(pose);
  }
  std::vector<Segment> segments = segments_from_labels({sim.trajectory});
  segments.push_back({0, "c4", first, poses.size() - 1, poses[first].t, poses.back().t});
  std::vector<StateModel> states = tangent_states();
  states.push_back(state("c4", {{"c4", "c4_exact", "fixed_in_object"}}));
  EstimationResult start = estimate_segments(states, {poses}, segments, labelled_options());
  ASSERT_TRUE(start.circle);
  for (auto& [name, p] : start.parameters) p.value += 3e-4;
  start.circle->center += Eigen::Vector2d(3e-4, -3e-4);
  start.circle->radius += 3e-4;
  const RefinementResult r = refine(states, {poses}, start, small_noise(), exact_options());
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_EQ(r.exact_states, (std::vector<std::string>{"c1", "c2", "c23", "c4"}));
  for (const auto& name : peg_parameters())
    EXPECT_NEAR(r.parameters.at(name).value, truth(sim, name), 1e-9) << name;
  // Its samples are in the problem, one residual each: all but the first
  // five, the boundary margin's 0.1 s after the change from free (among
  // them the two whose weights come from the poses their neighbours
  // predict, across the jump from the simulated free motion to the built
  // path, where the tip rim does not cross the surface).
  const RefinementResult without =
      refine(tangent_states(), {poses}, start, small_noise(), exact_options());
  EXPECT_EQ(r.residuals, without.residuals + 55);
  EXPECT_EQ(r.boundary_samples_left_out, without.boundary_samples_left_out + 5);
}

}  // namespace
}  // namespace contactid::test
