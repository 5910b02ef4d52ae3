// Estimation on labelled, exact simulated logs recovers the geometry to 1e-9.
#include <gtest/gtest.h>

#include <set>

#include "labelled_run.hpp"

namespace contactid::test {
namespace {

void expect_all_parameters(const EstimationResult& r, const sim::SimResult& sim, double rel) {
  for (const auto& [name, value] : sim.truth.parameters) {
    auto it = r.parameters.find(name);
    ASSERT_NE(it, r.parameters.end()) << name << " not estimated";
    EXPECT_NEAR(it->second.value, value, rel * std::abs(value))
        << name << " from " << it->second.source;
  }
}

TEST(LabelledExact, OneInsertionGivesEveryParameter) {
  const auto sim = sim::simulate(sim::SimConfig{});
  const auto r = estimate_labelled({sim.exact}, labelled_options(30));
  expect_all_parameters(r, sim, 1e-9);
  ASSERT_TRUE(r.circle.has_value());
  EXPECT_EQ(r.circle->method, "diametric");  // two clusters of rim points only
  EXPECT_EQ(r.parameters.at("hole_radius").source, "circle_diametric");
  EXPECT_FALSE(r.windows.empty());
  // rim points: c2's near rim, and c23's near rim and far wall
  EXPECT_EQ(r.points.size(), 3u);
}

TEST(LabelledExact, ThreeInsertionsFitACircle) {
  sim::SimConfig config;
  config.insertions = 3;
  const auto sim = sim::simulate(config);
  const auto r = estimate_labelled({sim.exact}, labelled_options());
  expect_all_parameters(r, sim, 1e-9);
  ASSERT_TRUE(r.circle.has_value());
  EXPECT_EQ(r.circle->method, "circle_fit") << ::testing::PrintToString(r.notes);
  EXPECT_EQ(r.points.size(), 9u);
}

TEST(LabelledExact, ThreeTrialsAsThreeInputs) {
  std::vector<Trajectory> inputs;
  sim::SimResult first;
  for (int k = 0; k < 3; ++k) {
    sim::SimConfig config;
    config.heading = 2.0 * k;
    auto sim = sim::simulate(config);
    inputs.push_back(sim.exact);
    if (k == 0) first = sim;
  }
  const auto r = estimate_labelled(inputs, labelled_options());
  expect_all_parameters(r, first, 1e-9);
  EXPECT_EQ(r.circle->method, "circle_fit") << ::testing::PrintToString(r.notes);
  std::set<std::size_t> seen;
  for (const auto& s : r.segments) seen.insert(s.input);
  EXPECT_EQ(seen.size(), 3u);
}

TEST(LabelledExact, LabelsThatAreNoStateAreNamedInTheNotes) {
  auto sim = sim::simulate(sim::SimConfig{});
  for (auto& l : sim.exact.labels)
    if (l == "free") l = "hovering";
  const auto r = estimate_labelled({sim.exact}, labelled_options());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("label 'hovering' is not a state of the task"), std::string::npos)
      << r.notes.front();
}

TEST(LabelledExact, BestStdSourceIsRecorded) {
  // Each parameter is its source state's estimate (of the pass it names),
  // and no state's first pass determines it with a smaller std.
  const auto sim = sim::simulate(sim::SimConfig{});
  const auto r = estimate_labelled({sim.exact}, labelled_options());
  std::size_t from_states = 0;
  for (const auto& [name, p] : r.parameters) {
    ASSERT_FALSE(p.source.empty()) << name;
    if (p.source.rfind("circle", 0) == 0) continue;  // the circle fit's
    const auto source = std::find_if(r.states.begin(), r.states.end(),
                                     [&](const StateEstimate& s) { return s.state == p.source; });
    ASSERT_NE(source, r.states.end()) << name << " from " << p.source;
    const Solution& pass = p.pass == 1 ? source->first_pass : source->solution;
    const int j = pass.index_of(name);
    ASSERT_GE(j, 0) << name << " from " << p.source;
    EXPECT_EQ(pass.x(j), p.value) << name;
    EXPECT_EQ(pass.std_of(static_cast<std::size_t>(j)), p.std) << name;
    for (const StateEstimate& other : r.states) {
      const int k = other.first_pass.index_of(name);
      if (k < 0 || !other.first_pass.identifiable) continue;
      EXPECT_LE(p.std, other.first_pass.std_of(static_cast<std::size_t>(k)))
          << name << ": " << other.state << " determines it better than " << p.source;
    }
    ++from_states;
  }
  EXPECT_GE(from_states, 3u);  // r, L and h at least
}

}  // namespace
}  // namespace contactid::test
