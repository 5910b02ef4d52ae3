// Noisy labelled estimation over 50 seeds (0.05 mm, 0.05 deg, 50 Hz, >= 2 s
// per state): every state's estimates, of both passes, are unbiased within 2
// standard errors of the mean, and the reported std agrees with the spread
// across seeds within +-30%.
#include <gtest/gtest.h>

#include <map>

#include "labelled_run.hpp"

namespace contactid::test {
namespace {

struct Tally {
  std::vector<double> errors;
  std::vector<double> stds;
};

void check_states() {
  constexpr int kSeeds = 50;
  std::map<std::string, Tally> tallies;  // "state:unknown"
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sim::SimConfig config;
    config.seed = static_cast<std::uint64_t>(seed);
    config.position_noise = 0.05e-3;
    config.orientation_noise = 0.05 * sim::kDeg;
    const auto sim = sim::simulate(config);
    const auto& ins = sim.truth.insertions[0];
    std::map<std::string, double> truths;
    for (const auto& [name, value] : sim.truth.parameters) truths[name] = value;
    truths["c2.x"] = ins.near_rim.x();
    truths["c2.y"] = ins.near_rim.y();
    truths["c3.x"] = ins.far_wall.x();
    truths["c3.y"] = ins.far_wall.y();

    const auto r = estimate_labelled({sim.trajectory}, labelled_options());
    auto tally = [&](const std::string& key, const Solution& sol) {
      for (std::size_t i = 0; i < sol.unknowns.size(); ++i) {
        const auto& name = sol.unknowns[i];
        tallies[key + ":" + name].errors.push_back(sol.x(static_cast<Eigen::Index>(i)) -
                                                   truths.at(name));
        tallies[key + ":" + name].stds.push_back(sol.std_of(i));
      }
    };
    for (const auto& st : r.states) {
      // Final (two-pass) estimates of every state.
      ASSERT_TRUE(st.solution.identifiable) << st.state << ": " << st.solution.reason;
      tally(st.state, st.solution);
      if (st.state == "c23") {
        // Uprighting alone: r, L, h come from regressor noise (LS would shrink
        // r towards 0), so pass 1 must refuse, naming the cause.
        EXPECT_FALSE(st.first_pass.identifiable);
        EXPECT_NE(st.first_pass.reason.find("errors in variables"), std::string::npos)
            << st.first_pass.reason;
      } else {
        ASSERT_TRUE(st.first_pass.identifiable) << st.state << ": " << st.first_pass.reason;
        tally(st.state + "/pass1", st.first_pass);
      }
    }
  }
  ASSERT_GE(tallies.size(), 21u);  // final c1: 3, c2: 4, c23: 7; pass 1 c1: 3, c2: 4
  for (const auto& [key, t] : tallies) {
    ASSERT_EQ(t.errors.size(), static_cast<std::size_t>(kSeeds)) << key;
    double mean = 0, mean_std = 0;
    for (std::size_t i = 0; i < t.errors.size(); ++i) {
      mean += t.errors[i] / kSeeds;
      mean_std += t.stds[i] / kSeeds;
    }
    double var = 0;
    for (double e : t.errors) var += (e - mean) * (e - mean) / (kSeeds - 1);
    const double spread = std::sqrt(var);
    const double standard_error = spread / std::sqrt(double(kSeeds));
    EXPECT_LT(std::abs(mean), 2.0 * standard_error)
        << key << ": bias " << mean << " vs standard error " << standard_error;
    EXPECT_NEAR(mean_std / spread, 1.0, 0.3)
        << key << ": reported std " << mean_std << " vs spread " << spread;
  }
}

TEST(LabelledNoise, EveryStateIsUnbiasedWithHonestStdOverFiftySeeds) { check_states(); }

}  // namespace
}  // namespace contactid::test

namespace contactid::test {
namespace {

// The hole from the rim points, with the points' shared dependence on the
// peg's radius and length carried into its std: one insertion (diametric
// points of c23) and three insertions (circle fit), 20 seeds each.
void check_hole_within_three_std(int insertions) {
  for (int seed = 101; seed <= 120; ++seed) {
    sim::SimConfig config;
    config.seed = static_cast<std::uint64_t>(seed);
    config.insertions = insertions;
    config.position_noise = 0.05e-3;
    config.orientation_noise = 0.05 * sim::kDeg;
    const auto sim = sim::simulate(config);
    const auto r = estimate_labelled({sim.trajectory}, labelled_options());
    for (const char* name : {"hole_center_x", "hole_center_y", "hole_radius"}) {
      const auto& p = r.parameters.at(name);
      EXPECT_LT(std::abs(p.value - truth(sim, name)), 3.0 * p.std)
          << name << " seed " << seed << " from " << p.source;
    }
  }
}

TEST(LabelledNoise, HoleFromOneInsertionIsWithinThreeStd) { check_hole_within_three_std(1); }
TEST(LabelledNoise, HoleFromThreeInsertionsIsWithinThreeStd) { check_hole_within_three_std(3); }

}  // namespace
}  // namespace contactid::test
