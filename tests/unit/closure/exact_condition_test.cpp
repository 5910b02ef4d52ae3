// The peg-in-hole plugins' exact conditions (ContactModel::exact_residual)
// against the simulator, an independent construction of the contacts: they
// vanish to rounding on its exact poses in every contact phase, and the inner
// extremum they solve is the global one.
#include <gtest/gtest.h>

#include <random>

#include "build_budget.hpp"
#include "exact_conditions.hpp"
#include "peg_support.hpp"

namespace contactid::test {
namespace {

// The oracle: a dense grid alone, exact to its resolution.
double dense_minimum(const peg::Trig2& f) {
  constexpr int kPoints = 200000;
  double best = f.value(0.0);
  for (int i = 1; i < kPoints; ++i) best = std::min(best, f.value(2.0 * M_PI * i / kPoints));
  return best;
}

TEST(ExactCondition, TheRimExtremumIsTheGlobalOne) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  // 6e7 evaluations: a tenth of them under the sanitizers.
  for (int trial = 0; trial < for_this_build(300, 30); ++trial) {
    peg::Trig2 f{n(rng), n(rng), n(rng), n(rng), n(rng)};
    if (trial % 3 == 0) f.c2 = f.s2 = 0.0;  // one local minimum only
    if (trial % 3 == 1) f.c1 = f.s1 = 0.0;  // two minima of equal depth
    double at = 0.0;
    const double found = peg::trig2_minimum(f, &at);
    const double grid = dense_minimum(f);
    // Never above the grid's (a local minimum instead of the global one
    // would be), and below it by no more than the grid's resolution.
    EXPECT_LE(found, grid + 1e-14) << trial;
    EXPECT_GE(found, grid - 1e-8) << trial;
    EXPECT_NEAR(f.value(at), found, 1e-15) << trial;
    EXPECT_NEAR(f.slope(at), 0.0, 1e-9) << trial;
  }
}

struct Residuals {
  double c1 = 0, c2 = 0, c3 = 0;
};

std::vector<double> truth_of(const sim::SimResult& sim, std::initializer_list<const char*> names) {
  std::vector<double> out;
  for (const char* name : names) out.push_back(truth(sim, name));
  return out;
}

// The three conditions of the shipped plugins at every exact sample of the
// phases labelled `label`; `worst` gets each one's largest |residual| and
// `lowest` each one's most negative.
// The shipped plugins' three conditions with a simulation's true parameters.
struct TrueConditions {
  explicit TrueConditions(const sim::SimResult& sim)
      : p1(truth_of(sim, {"peg_radius", "peg_length", "surface_height"})),
        p2(truth_of(sim, {"peg_radius", "surface_height", "hole_center_x", "hole_center_y",
                          "hole_radius"})),
        p3(truth_of(
            sim, {"peg_radius", "peg_length", "hole_center_x", "hole_center_y", "hole_radius"})) {}
  /// False when a plugin declines the pose.
  bool at(const PoseMatrix& pose, Residuals& r) const {
    return c1->exact_residual(pose.view(), p1, std::span<double>(&r.c1, 1)) &&
           c2->exact_residual(pose.view(), p2, std::span<double>(&r.c2, 1)) &&
           c3->exact_residual(pose.view(), p3, std::span<double>(&r.c3, 1));
  }
  std::shared_ptr<ContactModel> c1 = plugins().create_contact_model("c1_tangent");
  std::shared_ptr<ContactModel> c2 = plugins().create_contact_model("c2_tangent");
  std::shared_ptr<ContactModel> c3 = plugins().create_contact_model("c3_tangent");
  std::vector<double> p1, p2, p3;
};

// The worst and lowest residuals over the phase's exact poses; the number of
// poses checked, so that a phase that is not there cannot pass.
std::size_t conditions_over(const sim::SimResult& sim, const std::string& label, Residuals& worst,
                            Residuals& lowest) {
  const TrueConditions conditions(sim);
  std::size_t checked = 0;
  for (const auto& segment : phase_poses(sim.exact, sim, label))
    for (const PoseMatrix& pose : segment) {
      Residuals r;
      EXPECT_TRUE(conditions.at(pose, r)) << label << " at t = " << pose.t;
      ++checked;
      worst.c1 = std::max(worst.c1, std::abs(r.c1));
      worst.c2 = std::max(worst.c2, std::abs(r.c2));
      worst.c3 = std::max(worst.c3, std::abs(r.c3));
      lowest.c1 = std::min(lowest.c1, r.c1);
      lowest.c2 = std::min(lowest.c2, r.c2);
      lowest.c3 = std::min(lowest.c3, r.c3);
    }
  return checked;
}

sim::SimConfig tangent_config() {
  sim::SimConfig c;
  c.exact_rim_tangency = true;
  c.spin_rate = 10.0 * sim::kDeg;  // the conditions do not care how the peg turns about its axis
  c.rim_slip = 0.4e-3;
  return c;
}

TEST(ExactCondition, EveryContactHoldsOnTheSimulatorsExactPoses) {
  const sim::SimResult sim = sim::simulate(tangent_config());
  Residuals worst, lowest;
  EXPECT_GT(conditions_over(sim, "c1", worst, lowest), 50u);
  EXPECT_LT(worst.c1, 1e-12);
  worst = lowest = {};
  EXPECT_GT(conditions_over(sim, "c2", worst, lowest), 50u);
  EXPECT_LT(worst.c2, 1e-12);
  EXPECT_LT(lowest.c1, -1e-3);  // the tip goes below the surface, into the hole
  worst = lowest = {};
  EXPECT_GT(conditions_over(sim, "c23", worst, lowest), 50u);
  EXPECT_LT(worst.c2, 1e-12);
  EXPECT_LT(worst.c3, 1e-12);
}

TEST(ExactCondition, TheFixedAndTangentVariantsShareTheirCondition) {
  const sim::SimResult sim = sim::simulate(tangent_config());
  const PoseMatrix pose = phase_poses(sim.exact, sim, "c23").front().front();
  const std::vector<double> p =
      truth_of(sim, {"peg_radius", "peg_length", "hole_center_x", "hole_center_y", "hole_radius"});
  double fixed = 1.0, tangent = 2.0;
  ASSERT_TRUE(plugins()
                  .create_contact_model("c3_fixed")
                  ->exact_residual(pose.view(), p, std::span<double>(&fixed, 1)));
  ASSERT_TRUE(plugins()
                  .create_contact_model("c3_tangent")
                  ->exact_residual(pose.view(), p, std::span<double>(&tangent, 1)));
  EXPECT_EQ(fixed, tangent);
  const auto& record = *plugins().find("c2_fixed");
  EXPECT_EQ(record.exact_residuals, 1u);
  EXPECT_EQ(record.exact_parameters,
            (std::vector<std::string>{"peg_radius", "surface_height", "hole_center_x",
                                      "hole_center_y", "hole_radius"}));
}

TEST(ExactCondition, TheUndersideModelCutsIntoTheRimUnderHeadingChanges) {
  // The simulator's default c2 (the paper's model) keeps the contact on the
  // underside generator while the heading swings by 5 deg: the rim beside the
  // contact is then nearer the axis than r, which a physical peg cannot do.
  sim::SimConfig c;
  Residuals worst, lowest;
  EXPECT_GT(conditions_over(sim::simulate(c), "c2", worst, lowest), 50u);
  EXPECT_LT(lowest.c2, -1e-4);
  EXPECT_GT(lowest.c2, -3e-4);
  // Without heading changes the underside generator is the tangent one.
  c.c2_heading_amplitude = 0.0;
  worst = lowest = {};
  EXPECT_GT(conditions_over(sim::simulate(c), "c2", worst, lowest), 50u);
  EXPECT_LT(worst.c2, 1e-12);
}

std::vector<double> c4_truth(const sim::SimConfig& c) {
  return {c.peg_radius,    c.peg_length,    c.surface_height,
          c.hole_center_x, c.hole_center_y, c.hole_radius};
}

TEST(ExactCondition, TheTipRimOnTheHoleRimHoldsWhereItIsBuilt) {
  const sim::SimConfig c;
  const auto c4 = plugins().create_contact_model("c4_exact");
  const std::vector<double> truth = c4_truth(c);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> psi(-M_PI, M_PI), theta(0.05, 0.4), a(-M_PI, M_PI),
      off(-0.6, 0.6);
  int built = 0;
  // About one pose in twelve is a contact that can happen.
  for (int trial = 0; trial < for_this_build(2000, 400); ++trial) {
    // The peg leaning towards the hole over the rim point at psi + pi + off.
    const double heading = psi(rng);
    const PoseMatrix pose =
        tip_rim_on_rim(c, heading, theta(rng), a(rng), heading + M_PI + off(rng));
    // Only where the built point is the farther crossing, the other inside
    // the rim: a contact that can happen.
    if (std::abs(farthest_crossing(c, pose) - c.hole_radius) > 1e-12) continue;
    ++built;
    double r = 1.0;
    ASSERT_TRUE(c4->exact_residual(pose.view(), truth, std::span<double>(&r, 1)));
    EXPECT_NEAR(r, 0.0, 1e-12) << trial;
    // A rim 0.1 mm larger leaves the tip rim 0.1 mm inside it.
    std::vector<double> wider = truth;
    wider[5] += 1e-4;
    ASSERT_TRUE(c4->exact_residual(pose.view(), wider, std::span<double>(&r, 1)));
    EXPECT_NEAR(r, -1e-4, 1e-12) << trial;
  }
  EXPECT_GT(built, for_this_build(100, 20));
  // Lifted clear of the surface, the tip rim does not cross it.
  PoseMatrix lifted = tip_rim_on_rim(c, 0.0, 0.2, 0.0, M_PI + 0.3);
  lifted.position[2] += 0.01;
  double r = 0.0;
  EXPECT_FALSE(c4->exact_residual(lifted.view(), truth, std::span<double>(&r, 1)));
  EXPECT_EQ(plugins().find("c4_exact")->exact_parameters.size(), 6u);
}

}  // namespace
}  // namespace contactid::test

namespace contactid::test {
namespace {

// What the poses can tell near a boundary: the contacts' exact conditions,
// with the true parameters on the exact poses, in the first samples after
// c1 -> c2 (c1's, the tip going below the surface) and after c23 -> free
// (the larger of c2's and c3's, the peg leaving). Both motions start from
// rest, so the condition that stops holding grows as the cube of the time:
// micrometres after 0.1 s, below a residual's noise std (~0.1 mm at
// 0.05 mm / 0.05 deg) for several samples. docs/accuracy.md ("What the poses
// can tell at a boundary") quotes the figures printed.
TEST(ExactCondition, AtABoundaryFromRestTheOldContactFailsByMicrometresOnly) {
  sim::SimConfig c;
  c.insertions = 3;
  c.seed = 1;
  const sim::SimResult sim = sim::simulate(c);
  const std::vector<PoseMatrix> poses = to_matrices(sim.exact);
  const TrueConditions conditions(sim);
  auto residuals = [&](const PoseMatrix& pose) {
    Residuals r;
    EXPECT_TRUE(conditions.at(pose, r));
    return r;
  };
  int c1_to_c2 = 0, c23_to_free = 0;
  const auto& segments = sim.truth.segments;
  for (std::size_t s = 0; s + 1 < segments.size(); ++s) {
    const std::size_t first = segments[s + 1].first_index;
    std::vector<double> um;  // |residual| at samples 0..8 of the new state, micrometres
    if (segments[s].state == "c1" && segments[s + 1].state == "c2") {
      for (std::size_t k = 0; k < 9; ++k)
        um.push_back(1e6 * std::abs(residuals(poses[first + k]).c1));
      ++c1_to_c2;
    } else if (segments[s].state == "c23" && segments[s + 1].state == "free") {
      for (std::size_t k = 0; k < 9; ++k) {
        const Residuals r = residuals(poses[first + k]);
        um.push_back(1e6 * std::max(std::abs(r.c2), std::abs(r.c3)));
      }
      ++c23_to_free;
    } else {
      continue;
    }
    std::printf("[ figures  ] %s -> %s at sample %zu, um after 0..8 samples:",
                segments[s].state.c_str(), segments[s + 1].state.c_str(), first);
    for (double v : um) std::printf(" %.1f", v);
    std::printf("\n");
    // c1 still holds to 10 um 0.1 s into c2 (5 samples at 50 Hz: half the
    // least noise simulated here, 0.02 mm); c2 and c3 to 35 um 0.06 s after
    // the peg left. Then the failure grows.
    if (segments[s].state == "c1")
      EXPECT_LT(um[5], 10.0) << first;
    else
      EXPECT_LT(um[3], 35.0) << first;
    EXPECT_GT(um[8], 2.0 * um[5]) << first;
  }
  EXPECT_EQ(c1_to_c2, 3);
  EXPECT_EQ(c23_to_free, 3);
}

}  // namespace
}  // namespace contactid::test
