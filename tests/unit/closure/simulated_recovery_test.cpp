// The closure rows against the simulator, an independent implementation of
// the insertion geometry: on its exact poses every state's model recovers the
// true geometry and rim points to 1e-9 relative.
#include <gtest/gtest.h>

#include "contactid/sim/simulate.hpp"
#include "contactid/solve/solve.hpp"
#include "peg_support.hpp"

namespace contactid::test {
namespace {

const sim::SimResult& exact_insertion() {
  static const sim::SimResult result = sim::simulate(sim::SimConfig{});
  return result;
}

Solution solve_phase(const StateModel& st, const std::string& label) {
  const auto& s = exact_insertion();
  const auto poses = phase_poses(s.exact, s, label);
  std::vector<SegmentPoses> segs;
  for (const auto& p : poses) segs.push_back({p, 0});
  return solve_system(build_state_system(st, segs), {});
}

void expect_value(const Solution& s, const std::string& name, double truth) {
  const int i = s.index_of(name);
  ASSERT_GE(i, 0) << name;
  EXPECT_NEAR(s.x(i), truth, 1e-9 * std::abs(truth)) << name;
}

TEST(SimulatedExact, C1TangentRecoversRadiusLengthHeight) {
  const Solution s = solve_phase(c1_tangent(), "c1");
  ASSERT_TRUE(s.identifiable) << s.reason;
  expect_value(s, "peg_radius", truth(exact_insertion(), "peg_radius"));
  expect_value(s, "peg_length", truth(exact_insertion(), "peg_length"));
  expect_value(s, "surface_height", truth(exact_insertion(), "surface_height"));
}

TEST(SimulatedExact, C2TangentRecoversRadiusHeightAndNearRim) {
  const Solution s = solve_phase(c2_tangent(), "c2");
  ASSERT_TRUE(s.identifiable) << s.reason;
  const auto& rim = exact_insertion().truth.insertions[0].near_rim;
  expect_value(s, "peg_radius", truth(exact_insertion(), "peg_radius"));
  expect_value(s, "surface_height", truth(exact_insertion(), "surface_height"));
  expect_value(s, "c2.x", rim.x());
  expect_value(s, "c2.y", rim.y());
}

TEST(SimulatedExact, C2FixedPointIsIdentifiedByHeadingChanges) {
  const Solution s = solve_phase(state("c2", {{"c2", "c2_fixed", "pivot_on_edge"}}), "c2");
  ASSERT_TRUE(s.identifiable) << s.reason;
  const auto& rim = exact_insertion().truth.insertions[0].near_rim;
  expect_value(s, "surface_height", truth(exact_insertion(), "surface_height"));
  expect_value(s, "c2.x", rim.x());
  expect_value(s, "c2.y", rim.y());
  const double r = std::hypot(s.x(s.index_of("c2.u")), s.x(s.index_of("c2.v")));
  EXPECT_NEAR(r, truth(exact_insertion(), "peg_radius"), 1e-9 * 0.005);
}

TEST(SimulatedExact, C23TangentRecoversEverythingFromUprighting) {
  const Solution s = solve_phase(c23_tangent(), "c23");
  ASSERT_TRUE(s.identifiable) << s.reason;
  const auto& ins = exact_insertion().truth.insertions[0];
  for (const char* name : {"peg_radius", "peg_length", "surface_height"})
    expect_value(s, name, truth(exact_insertion(), name));
  expect_value(s, "c2.x", ins.near_rim.x());
  expect_value(s, "c2.y", ins.near_rim.y());
  expect_value(s, "c3.x", ins.far_wall.x());
  expect_value(s, "c3.y", ins.far_wall.y());
  // Uprighting is a rotation about one axis: DESIGN.md section 3 measured a
  // column-scaled condition number near 800 for 18 -> 2 deg.
  EXPECT_GT(s.condition_number, 10.0);
  EXPECT_LT(s.condition_number, 1e5);
}

TEST(SimulatedExact, C23FixedPointVariantsAreNotIdentifiedByUprightingAlone) {
  const Solution s = solve_phase(
      state("c23", {{"c2", "c2_fixed", "pivot_on_edge"}, {"c3", "c3_fixed", "slide_along_axis"}}),
      "c23");
  EXPECT_FALSE(s.identifiable);
  EXPECT_NE(s.reason.find("rank deficient"), std::string::npos) << s.reason;
  ASSERT_FALSE(s.unidentifiable.empty());
  // For want of rotation about other axes: the contact offsets on the peg.
  bool names_offset = false;
  for (const auto& d : s.unidentifiable)
    for (const char* offset : {"c2.u", "c2.v", "c3.u", "c3.v"})
      names_offset |= d.find(offset) != std::string::npos;
  EXPECT_TRUE(names_offset) << s.unidentifiable.front();
  EXPECT_EQ(s.x.size(), 0) << "no numbers for a rank-deficient problem";
}

TEST(SimulatedExact, ThreeInsertionsShareGlobalsAndKeepTheirOwnRimPoints) {
  sim::SimConfig config;
  config.insertions = 3;
  const auto sim = sim::simulate(config);
  const auto poses = phase_poses(sim.exact, sim, "c23");
  ASSERT_EQ(poses.size(), 3u);
  std::vector<SegmentPoses> segs;
  for (const auto& p : poses) segs.push_back({p, 0});
  const Solution s = solve_system(build_state_system(c23_tangent(), segs), {});
  ASSERT_TRUE(s.identifiable) << s.reason;
  for (int k = 0; k < 3; ++k) {
    const std::string i = "[" + std::to_string(k) + "]";
    expect_value(s, "c2.x" + i, sim.truth.insertions[k].near_rim.x());
    expect_value(s, "c3.y" + i, sim.truth.insertions[k].far_wall.y());
  }
  expect_value(s, "peg_length", config.peg_length);
}

}  // namespace
}  // namespace contactid::test
