// A state whose first pass is implausible (outside the task's bounds) gives
// nothing: no parameter from either pass and no rim point for the circle; a
// circle whose points depend on a global without an estimate is not fitted.
// Exact simulated logs of three insertions on deliberately wrong labels, as
// a wrong segmentation gives them.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "labelled_run.hpp"

namespace contactid::test {
namespace {

// The example task's bounds (examples/peg_in_hole/task.yaml).
EstimationOptions bounded_options() {
  EstimationOptions o = labelled_options();
  o.bounds = {{"peg_radius", {0.0, 0.1}}, {"peg_length", {0.0, 1.0}}, {"hole_radius", {0.0, 0.1}}};
  return o;
}

sim::SimResult three_insertions() {
  sim::SimConfig config;
  config.insertions = 3;
  return sim::simulate(config);
}

bool has_note(const EstimationResult& r, const std::string& text) {
  return std::any_of(r.notes.begin(), r.notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

std::size_t points_of(const EstimationResult& r, const std::string& state) {
  return static_cast<std::size_t>(
      std::count_if(r.points.begin(), r.points.end(),
                    [&](const EnvironmentPoint& p) { return p.state == state; }));
}

TEST(LabelledRejection, APlausibleStateKeepsItsRimPoints) {
  const auto sim = three_insertions();
  const auto r = estimate_labelled({sim.exact}, bounded_options());
  EXPECT_EQ(points_of(r, "c2"), 3u);
  EXPECT_EQ(points_of(r, "c23"), 6u);
  EXPECT_FALSE(has_note(r, "left out")) << ::testing::PrintToString(r.notes);
  ASSERT_TRUE(r.circle.has_value());
  EXPECT_EQ(r.circle->method, "circle_fit");
  EXPECT_NEAR(r.circle->radius, truth(sim, "hole_radius"), 1e-9);
}

// Free motion labelled c2: c2's first pass puts the peg radius at -3.4 mm.
// Its rim points (7 segments) scattered around the hole moved the fitted
// radius to 6.6 +- 0.9 mm; without them the c23 points give the 5.5 mm.
TEST(LabelledRejection, AnImplausibleStateGivesNoRimPoints) {
  auto sim = three_insertions();
  for (auto& l : sim.exact.labels)
    if (l == "free") l = "c2";
  const auto r = estimate_labelled({sim.exact}, bounded_options());
  EXPECT_TRUE(has_note(r, "state c2 gives no parameter: peg_radius = -"))
      << ::testing::PrintToString(r.notes);
  EXPECT_EQ(points_of(r, "c2"), 0u);
  EXPECT_EQ(points_of(r, "c23"), 6u);
  EXPECT_TRUE(has_note(r,
                       "state c2: its 7 rim points are left out of the circle: its first pass "
                       "is implausible (peg_radius = -"))
      << ::testing::PrintToString(r.notes);
  for (const auto& [name, p] : r.parameters) EXPECT_NE(p.source, "c2") << name;
  ASSERT_TRUE(r.circle.has_value());
  EXPECT_EQ(r.circle->method, "circle_fit");
  EXPECT_EQ(r.circle->points, 6u);
  EXPECT_NEAR(r.circle->radius, truth(sim, "hole_radius"), 1e-9);
}

// Labels 30 samples late: c1 (peg radius -0.6 mm) and c23 (-0.06 mm) are
// rejected in pass 1. Re-solved with c2's radius and height fixed, either
// would still give a peg length (c23's: 98.9 mm +- 0.26 mm for 100 mm), but a
// rejected state gives no parameter from its second pass either.
TEST(LabelledRejection, ARejectedStateGivesNoParameterFromItsSecondPass) {
  auto sim = three_insertions();
  auto& labels = sim.exact.labels;
  for (std::size_t i = labels.size(); i-- > 30;) labels[i] = labels[i - 30];
  const auto r = estimate_labelled({sim.exact}, bounded_options());
  EXPECT_TRUE(has_note(r, "state c1 gives no parameter")) << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(has_note(r, "state c23 gives no parameter")) << ::testing::PrintToString(r.notes);
  for (const auto& [name, p] : r.parameters) {
    EXPECT_NE(p.source, "c1") << name;
    EXPECT_NE(p.source, "c23") << name;
  }
  EXPECT_EQ(r.parameters.count("peg_length"), 0u);
  EXPECT_EQ(points_of(r, "c23"), 0u);
  EXPECT_TRUE(has_note(r, "state c23: its 6 rim points are left out of the circle"))
      << ::testing::PrintToString(r.notes);
  // c1 has no rim points: nothing to leave out, no such note.
  EXPECT_FALSE(has_note(r, "state c1: its")) << ::testing::PrintToString(r.notes);
}

// A peg-length bound below the true length: c1 is rejected, c23 (whose pass
// 1 is refused on noisy data) re-solves the length but it is out of bounds,
// so no state gives it. The c23 rim points move with the peg length; with
// its std unknown the fit's covariance would leave that out, so the fit is
// refused and names the parameter. The diametric circle, whose covariance
// comes from c23's own solution (the length free), remains.
TEST(LabelledRejection, TheCircleFitIsRefusedWhenItsPointsDependOnAGlobalWithoutEstimate) {
  sim::SimConfig config;
  config.insertions = 3;
  config.seed = 1;
  config.position_noise = 0.05e-3;
  config.orientation_noise = 0.05 * sim::kDeg;
  const auto sim = sim::simulate(config);

  const auto control = estimate_labelled({sim.trajectory}, bounded_options());
  ASSERT_TRUE(control.circle.has_value());
  EXPECT_EQ(control.circle->method, "circle_fit") << ::testing::PrintToString(control.notes);

  auto options = bounded_options();
  options.bounds["peg_length"] = {0.0, 0.5 * truth(sim, "peg_length")};
  const auto r = estimate_labelled({sim.trajectory}, options);
  EXPECT_EQ(r.parameters.count("peg_length"), 0u);
  EXPECT_GT(points_of(r, "c23"), 0u);
  EXPECT_TRUE(has_note(r,
                       "circle fit through the rim points: the points of state c23 depend on "
                       "peg_length, which has no estimate"))
      << ::testing::PrintToString(r.notes);
  ASSERT_TRUE(r.circle.has_value());
  EXPECT_EQ(r.circle->method, "diametric");
  EXPECT_EQ(r.parameters.at("hole_radius").source, "circle_diametric");
}

}  // namespace
}  // namespace contactid::test
