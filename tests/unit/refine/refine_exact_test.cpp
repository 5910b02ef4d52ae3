// The refinement on exact simulated poses: it recovers the truth from a start
// that is off, its ceres::Covariance equals the from-scratch Cramér-Rao
// bound, data that cannot pin the circle (by the condition number or by the
// circle's own std) falls back to free points, and bad
// input is refused.
#include <gtest/gtest.h>

#include <stdexcept>

#include "refine_support.hpp"

namespace contactid::test {
namespace {

TEST(RefineExact, RecoversEveryParameterFromAStartThatIsOff) {
  const sim::SimResult sim = sim::simulate(exact_config());
  EstimationResult start = estimate_labelled({sim.trajectory}, labelled_options());
  for (auto& [name, p] : start.parameters) p.value += 3e-4;
  ASSERT_TRUE(start.circle);
  start.circle->center += Eigen::Vector2d(3e-4, -3e-4);
  start.circle->radius += 3e-4;
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  const RefinementResult r =
      refine(tangent_states(), poses, start, small_noise(), refinement_options());
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.std_scale, 1.0);
  for (const auto& name : peg_parameters()) {
    ASSERT_TRUE(r.parameters.count(name)) << name;
    const RefinedParameter& p = r.parameters.at(name);
    EXPECT_NEAR(p.value, truth(sim, name), 1e-9) << name;
    EXPECT_NEAR(p.start, truth(sim, name) + 3e-4, 1e-6) << name;
  }
}

TEST(RefineExact, CeresCovarianceEqualsTheCramerRaoBound) {
  // At exact data the residuals vanish, so the terms in which the two differ
  // (the weights' dependence on y, the loss) vanish too. The least-squares
  // std is ceres::Covariance's.
  RefinementOptions least_squares = refinement_options();
  least_squares.instruments = false;
  const RefinedRun run = refined_run(exact_config(), small_noise(), least_squares);
  ASSERT_TRUE(run.refined.identifiable) << run.refined.reason;
  for (const auto& name : peg_parameters()) {
    const RefinedParameter& p = run.refined.parameters.at(name);
    EXPECT_GT(p.crlb_std, 0.0) << name;
    EXPECT_NEAR(p.std / p.crlb_std, 1.0, 1e-6) << name;
  }
  EXPECT_LT(run.refined.condition_number, 1e3);
}

TEST(RefineExact, TheInstrumentedAnswerIsExactAndItsStdTheBound) {
  // On exact data the neighbours' cubic predicts each pose to ~1e-7 of the
  // motion, so the instruments are the regressors to that order and the
  // sandwich is the inverse information: std / CRLB = 1 within 1e-3 (the
  // empirical meat is ~0 here; measured 6e-5).
  const RefinedRun run = refined_run(exact_config(), small_noise());
  ASSERT_TRUE(run.refined.identifiable) << run.refined.reason;
  bool noted = false;
  for (const auto& n : run.refined.notes) noted = noted || n.rfind("instrumented", 0) == 0;
  EXPECT_TRUE(noted);
  for (const auto& name : peg_parameters()) {
    const RefinedParameter& p = run.refined.parameters.at(name);
    EXPECT_NEAR(p.value, truth(run.sim, name), 1e-9) << name;
    EXPECT_NEAR(p.std / p.crlb_std, 1.0, 1e-3) << name;
  }
}

TEST(RefineExact, OneInsertionFromOneHeadingRefinesWithTheRimPointsFree) {
  // Near rim and far wall only: no circle through two clusters.
  const sim::SimResult sim = sim::simulate(exact_config(1));
  const EstimationResult start = estimate_labelled({sim.trajectory}, labelled_options());
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  const RefinementResult r =
      refine(tangent_states(), poses, start, small_noise(), refinement_options());
  ASSERT_TRUE(r.identifiable) << r.reason;
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("not identifiable: condition number"), std::string::npos)
      << r.notes.front();
  EXPECT_NE(r.notes.front().find("hole_center_y"), std::string::npos) << r.notes.front();
  for (const char* name : {"hole_center_x", "hole_center_y", "hole_radius"})
    EXPECT_FALSE(r.parameters.count(name)) << name;
  for (const char* name : {"peg_radius", "peg_length", "surface_height"}) {
    ASSERT_TRUE(r.parameters.count(name)) << name;
    EXPECT_NEAR(r.parameters.at(name).value, truth(sim, name), 1e-9) << name;
  }
}

// Under the condition limit the points can still leave the circle loose:
// through one heading at the simulator's noise the centre's coordinate along
// the rim's tangent can come out with a std of about the radius, where the
// two-pass circle fit gave micrometres. Labelled seeds 70, 147 and 233 of
// 1-300 do so; the std alone then sends the circle back to its two-pass
// values. Three headings of the same noise seed pin it.
TEST(RefineExact, ACircleThePointsDoNotPinKeepsItsTwoPassValues) {
  for (const int insertions : {1, 3}) {
    sim::SimConfig c = exact_config(insertions);
    c.position_noise = 0.05e-3;
    c.orientation_noise = 0.05 * sim::kDeg;
    c.seed = 147;
    const RefinedRun run = refined_run(c, default_noise());
    ASSERT_TRUE(run.refined.identifiable) << run.refined.reason;
    const std::string note = run.refined.notes.empty() ? "" : run.refined.notes.front();
    EXPECT_EQ(note.find("not pinned: hole_center_y std") != std::string::npos, insertions == 1)
        << insertions << " insertions: " << note;
    const double radius = truth(run.sim, "hole_radius");
    if (insertions == 1) {
      // The condition limit let the circle through: its note would say so.
      EXPECT_EQ(note.find("not identifiable: condition number"), std::string::npos) << note;
      for (const char* name : {"hole_center_x", "hole_center_y", "hole_radius"})
        EXPECT_FALSE(run.refined.parameters.count(name)) << name;
      EXPECT_LT(run.two_pass.parameters.at("hole_center_y").std, 0.01 * radius);
    } else {
      for (const char* name : {"hole_center_x", "hole_center_y", "hole_radius"}) {
        ASSERT_TRUE(run.refined.parameters.count(name)) << name;
        EXPECT_LT(run.refined.parameters.at(name).std, 0.01 * radius) << name;
      }
    }
  }
}

TEST(RefineExact, WithoutCircleNamesTheRimPointsStayFree) {
  const sim::SimResult sim = sim::simulate(exact_config());
  const EstimationResult start = estimate_labelled({sim.trajectory}, labelled_options());
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  RefinementOptions options = refinement_options();
  options.circle_radius.clear();
  const RefinementResult r = refine(tangent_states(), poses, start, small_noise(), options);
  ASSERT_TRUE(r.identifiable) << r.reason;
  EXPECT_EQ(r.parameters.size(), 3u);
  EXPECT_NEAR(r.parameters.at("peg_radius").value, truth(sim, "peg_radius"), 1e-9);
}

TEST(RefineFit, ANoiseModelTenTimesTooSmallDoesNotFit) {
  // chi2/dof ~ 100: the result says the models do not fit, instead of
  // reporting stds ten times too small.
  sim::SimConfig c = exact_config();
  c.position_noise = 0.05e-3;
  c.orientation_noise = 0.05 * sim::kDeg;
  const PoseNoise tenth{0.1 * c.position_noise, 0.1 * c.orientation_noise, 0};
  const RefinedRun run = refined_run(c, tenth);
  EXPECT_FALSE(run.refined.fits);
  EXPECT_GT(run.refined.chi2 / run.refined.dof, 50.0);
  bool noted = false;
  for (const auto& n : run.refined.notes)
    noted = noted || n.find("do not fit the data") != std::string::npos;
  EXPECT_TRUE(noted);
  // The right noise model fits.
  EXPECT_TRUE(refined_run(c, default_noise()).refined.fits);
}

TEST(RefineExact, AZeroNoiseModelIsRefused) {
  const sim::SimResult sim = sim::simulate(exact_config(1));
  const EstimationResult start = estimate_labelled({sim.trajectory}, labelled_options());
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  EXPECT_THROW(refine(tangent_states(), poses, start, PoseNoise{}, refinement_options()),
               std::invalid_argument);
}

TEST(RefineExact, StatesOutsideTheBoundsTakeNoPart) {
  const sim::SimResult sim = sim::simulate(exact_config(1));
  const EstimationResult start = estimate_labelled({sim.trajectory}, labelled_options());
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  RefinementOptions options = refinement_options();
  // Every state of the simulated insertion (c1, c2, c23) has the height.
  options.bounds["surface_height"] = {0.5, 1.0};
  const RefinementResult r = refine(tangent_states(), poses, start, small_noise(), options);
  EXPECT_FALSE(r.identifiable);
  EXPECT_TRUE(r.parameters.empty());
  EXPECT_TRUE(r.states.empty());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("outside the bounds"), std::string::npos) << r.notes.front();
}

}  // namespace
}  // namespace contactid::test
