// Hole-axis and grasp tilts: the reported pose is the untilted one carried
// through the conventions of config.hpp, built here from the rotation vectors
// independently of the simulator's own code.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "contactid/errors.hpp"
#include "contactid/pose.hpp"
#include "contactid/sim/simulate.hpp"

namespace contactid::sim {
namespace {

constexpr double kTol = 1e-12;

// exp(v^) as the conventions define it: AngleAxisd(|v|, v / |v|).
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& v) {
  if (v.norm() == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
}

// A config that exercises noise, several insertions and spin, so that every
// phase kind and the noise path are covered.
SimConfig busy_config() {
  SimConfig c;
  c.insertions = 2;
  c.position_noise = 1e-4;
  c.orientation_noise = 0.05 * kDeg;
  c.spin_rate = 10.0 * kDeg;
  c.seed = 17;
  return c;
}

void expect_same_labels_and_segments(const SimResult& a, const SimResult& b) {
  EXPECT_EQ(a.trajectory.labels, b.trajectory.labels);
  EXPECT_EQ(a.exact.labels, b.exact.labels);
  ASSERT_EQ(a.truth.segments.size(), b.truth.segments.size());
  for (std::size_t s = 0; s < a.truth.segments.size(); ++s) {
    EXPECT_EQ(a.truth.segments[s].state, b.truth.segments[s].state);
    EXPECT_EQ(a.truth.segments[s].first_index, b.truth.segments[s].first_index);
    EXPECT_EQ(a.truth.segments[s].last_index, b.truth.segments[s].last_index);
    EXPECT_EQ(a.truth.segments[s].t_begin, b.truth.segments[s].t_begin);
    EXPECT_EQ(a.truth.segments[s].t_end, b.truth.segments[s].t_end);
  }
}

void expect_identical(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.samples[i].t, b.samples[i].t) << i;
    EXPECT_EQ(a.samples[i].p, b.samples[i].p) << i;
    EXPECT_EQ(a.samples[i].q, b.samples[i].q) << i;
  }
}

// The busy insertion simulated upright and with the tilts (degrees), and
// the rotations and pivot the conventions make of them.
struct TiltedPair {
  SimResult upright, tilted;
  Eigen::Matrix3d R_g, R_e;
  Eigen::Vector3d c;
};

TiltedPair tilted_pair(double grasp_x_deg, double grasp_y_deg, double hole_x_deg,
                       double hole_y_deg) {
  SimConfig tilted = busy_config();
  tilted.grasp_tilt_x = grasp_x_deg * kDeg;
  tilted.grasp_tilt_y = grasp_y_deg * kDeg;
  tilted.hole_tilt_x = hole_x_deg * kDeg;
  tilted.hole_tilt_y = hole_y_deg * kDeg;
  TiltedPair out{simulate(busy_config()),
                 simulate(tilted),
                 exp_so3({tilted.grasp_tilt_x, tilted.grasp_tilt_y, 0.0}),
                 exp_so3({tilted.hole_tilt_x, tilted.hole_tilt_y, 0.0}),
                 {tilted.hole_center_x, tilted.hole_center_y, tilted.surface_height}};
  EXPECT_EQ(out.upright.exact.size(), out.tilted.exact.size());
  return out;
}

TEST(SimTilt, ExplicitZeroTiltsGiveTheDefaultOutputExactly) {
  const SimConfig defaults = busy_config();
  SimConfig zeros = busy_config();
  zeros.hole_tilt_x = 0.0;
  zeros.hole_tilt_y = 0.0;
  zeros.grasp_tilt_x = 0.0;
  zeros.grasp_tilt_y = 0.0;
  const SimResult a = simulate(defaults);
  const SimResult b = simulate(zeros);
  expect_identical(a.exact, b.exact);
  expect_identical(a.trajectory, b.trajectory);
  expect_same_labels_and_segments(a, b);
  EXPECT_EQ(truth_to_json(a), truth_to_json(b));
}

TEST(SimTilt, GraspTiltKeepsThePegAxisAndPositionOfTheUntiltedRun) {
  const TiltedPair run = tilted_pair(2.0, -5.0, 0.0, 0.0);
  const SimResult &a = run.upright, &b = run.tilted;
  const Eigen::Matrix3d& R_g = run.R_g;
  ASSERT_EQ(a.exact.size(), b.exact.size());
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  double largest_tool_z_change = 0.0;
  for (std::size_t i = 0; i < a.exact.size(); ++i) {
    const PoseMatrix peg = to_matrix(a.exact.samples[i]);
    const PoseMatrix tool = to_matrix(b.exact.samples[i]);
    EXPECT_LT((tool.R() * R_g * ez - peg.R() * ez).norm(), kTol) << i;
    EXPECT_LT((tool.R() * R_g - peg.R()).norm(), kTol) << i;
    EXPECT_EQ(a.exact.samples[i].p, b.exact.samples[i].p) << i;
    largest_tool_z_change = std::max(largest_tool_z_change, (tool.R() * ez - peg.R() * ez).norm());

    // The noise is drawn as before and applied to the reported (tool) pose.
    const PoseMatrix peg_noisy = to_matrix(a.trajectory.samples[i]);
    const PoseMatrix tool_noisy = to_matrix(b.trajectory.samples[i]);
    EXPECT_EQ(a.trajectory.samples[i].p, b.trajectory.samples[i].p) << i;
    EXPECT_LT((peg.R().transpose() * peg_noisy.R() - tool.R().transpose() * tool_noisy.R()).norm(),
              kTol)
        << i;
  }
  // The tool's own z axis does move off the peg axis (by the grasp tilt).
  EXPECT_GT(largest_tool_z_change, 0.05);
  expect_same_labels_and_segments(a, b);
}

TEST(SimTilt, HoleTiltTurnsEveryPoseAboutTheHoleCentreOnTheSurface) {
  const TiltedPair run = tilted_pair(0.0, 0.0, 4.0, -3.0);
  const SimResult &a = run.upright, &b = run.tilted;
  const Eigen::Matrix3d& R_e = run.R_e;
  const Eigen::Vector3d& c = run.c;
  ASSERT_EQ(a.exact.size(), b.exact.size());
  for (std::size_t i = 0; i < a.exact.size(); ++i) {
    const PoseMatrix in_e = to_matrix(a.exact.samples[i]);
    const PoseMatrix in_w = to_matrix(b.exact.samples[i]);
    EXPECT_LT((R_e.transpose() * (in_w.p() - c) + c - in_e.p()).norm(), kTol) << i;
    EXPECT_LT((R_e.transpose() * in_w.R() - in_e.R()).norm(), kTol) << i;

    // Same noise draws, on top of the reported pose.
    const PoseMatrix in_e_noisy = to_matrix(a.trajectory.samples[i]);
    const PoseMatrix in_w_noisy = to_matrix(b.trajectory.samples[i]);
    EXPECT_LT(((in_w_noisy.p() - in_w.p()) - (in_e_noisy.p() - in_e.p())).norm(), kTol) << i;
    EXPECT_LT(
        (in_e.R().transpose() * in_e_noisy.R() - in_w.R().transpose() * in_w_noisy.R()).norm(),
        kTol)
        << i;
  }
  expect_same_labels_and_segments(a, b);
}

TEST(SimTilt, BothTiltsComposeAsTheConventionsSay) {
  const TiltedPair run = tilted_pair(3.0, 7.0, -6.0, 1.0);
  const SimResult &a = run.upright, &b = run.tilted;
  const Eigen::Matrix3d &R_e = run.R_e, &R_g = run.R_g;
  const Eigen::Vector3d& c = run.c;
  ASSERT_EQ(a.exact.size(), b.exact.size());
  for (std::size_t i = 0; i < a.exact.size(); ++i) {
    const PoseMatrix in_e = to_matrix(a.exact.samples[i]);
    const PoseMatrix in_w = to_matrix(b.exact.samples[i]);
    EXPECT_LT((R_e * in_e.R() * R_g.transpose() - in_w.R()).norm(), kTol) << i;
    EXPECT_LT((c + R_e * (in_e.p() - c) - in_w.p()).norm(), kTol) << i;
  }
}

TEST(SimTilt, OutOfRangeOrNanTiltIsAConfigErrorNamingTheField) {
  const std::pair<const char*, std::function<double&(SimConfig&)>> fields[] = {
      {"hole_tilt_x", [](SimConfig& c) -> double& { return c.hole_tilt_x; }},
      {"hole_tilt_y", [](SimConfig& c) -> double& { return c.hole_tilt_y; }},
      {"grasp_tilt_x", [](SimConfig& c) -> double& { return c.grasp_tilt_x; }},
      {"grasp_tilt_y", [](SimConfig& c) -> double& { return c.grasp_tilt_y; }},
  };
  for (const auto& [name, field] : fields) {
    for (const double bad : {11.0 * kDeg, -11.0 * kDeg, std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity()}) {
      SimConfig c;
      field(c) = bad;
      const auto errors = config_errors(c);
      ASSERT_EQ(errors.size(), 1u) << name << " = " << bad;
      EXPECT_EQ(errors.front().rfind(std::string(name) + ":", 0), 0u) << errors.front();
      EXPECT_THROW(simulate(c), ConfigError) << name;
    }
    SimConfig at_limit;
    field(at_limit) = -10.0 * kDeg;
    EXPECT_TRUE(config_errors(at_limit).empty()) << name;
  }
}

TEST(SimTilt, TruthListsTheTiltsOnlyWhenOneIsNonZero) {
  const nlohmann::json upright = truth_to_json(simulate(SimConfig{}));
  EXPECT_EQ(upright.at("parameters").size(), 6u);
  for (const char* name :
       {"environment_tilt_x", "environment_tilt_y", "grasp_tilt_x", "grasp_tilt_y"})
    EXPECT_FALSE(upright.at("parameters").contains(name)) << name;
  for (const char* name : {"hole_tilt_x", "hole_tilt_y", "grasp_tilt_x", "grasp_tilt_y"})
    EXPECT_EQ(upright.at("config").at(name).get<double>(), 0.0) << name;

  SimConfig c;
  c.grasp_tilt_y = 1.5 * kDeg;  // one non-zero lists all four
  const SimResult r = simulate(c);
  ASSERT_EQ(r.truth.parameters.size(), 10u);
  const nlohmann::json tilted = truth_to_json(r);
  const nlohmann::json& parameters = tilted.at("parameters");
  // Named for the environment as a whole: the hole tilts with its surface.
  EXPECT_EQ(parameters.at("environment_tilt_x").get<double>(), 0.0);
  EXPECT_EQ(parameters.at("environment_tilt_y").get<double>(), 0.0);
  EXPECT_EQ(parameters.at("grasp_tilt_x").get<double>(), 0.0);
  EXPECT_EQ(parameters.at("grasp_tilt_y").get<double>(), c.grasp_tilt_y);
  EXPECT_EQ(parameters.at("peg_radius").get<double>(), c.peg_radius);
  EXPECT_EQ(tilted.at("config").at("grasp_tilt_y").get<double>(), c.grasp_tilt_y);
}

}  // namespace
}  // namespace contactid::sim
