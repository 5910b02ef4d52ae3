// Noise statistics and reproducibility.
#include <gtest/gtest.h>

#include <cmath>

#include "contactid/sim/simulate.hpp"
#include "sim_test_helpers.hpp"

namespace contactid::sim {
namespace {

SimConfig noisy_config() {
  SimConfig c;
  c.rate = 10000.0;  // 100k samples: the std estimates are good to ~0.3%
  c.position_noise = 1e-4;
  c.orientation_noise = 1e-3;
  c.seed = 42;
  return c;
}

const SimResult& noisy() {
  static const SimResult r = simulate(noisy_config());
  return r;
}

TEST(SimNoise, PositionResidualsHaveTheConfiguredStd) {
  const SimResult& r = noisy();
  const double sigma = r.config.position_noise;
  const auto& a = r.trajectory.samples;
  const auto& b = r.exact.samples;
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 90000u);
  const double n = static_cast<double>(a.size());
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double e = a[i].p[axis] - b[i].p[axis];
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n;
    const double std = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(std, sigma, 0.05 * sigma) << "axis " << axis;
    EXPECT_LT(std::abs(mean), 5.0 * sigma / std::sqrt(n)) << "axis " << axis;
  }
}

TEST(SimNoise, RotationResidualsHaveTheConfiguredStd) {
  const SimResult& r = noisy();
  const double sigma = r.config.orientation_noise;
  const double n = static_cast<double>(r.trajectory.size());
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  double angle2 = 0.0;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const Eigen::Matrix3d Ra = to_matrix(r.exact.samples[i]).R();
    const Eigen::Matrix3d Rb = to_matrix(r.trajectory.samples[i]).R();
    const Eigen::AngleAxisd d(Ra.transpose() * Rb);  // R_noisy = R Exp(omega)
    const Eigen::Vector3d omega = d.angle() * d.axis();
    sum2 += omega.cwiseProduct(omega);
    angle2 += d.angle() * d.angle();
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(std::sqrt(sum2[axis] / n), sigma, 0.05 * sigma) << "axis " << axis;
  }
  // |omega|^2 / sigma^2 is chi-square with 3 degrees of freedom.
  EXPECT_NEAR(std::sqrt(angle2 / (3.0 * n)), sigma, 0.05 * sigma);
}

TEST(SimNoise, OutputQuaternionsAreUnitWithNonNegativeW) {
  for (const auto& s : noisy().trajectory.samples) {
    ASSERT_GE(s.q[0], 0.0);
    ASSERT_NEAR(std::hypot(std::hypot(s.q[0], s.q[1]), std::hypot(s.q[2], s.q[3])), 1.0, 1e-15);
  }
}

bool same_samples(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size() || a.labels != b.labels) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.samples[i].t != b.samples[i].t || a.samples[i].p != b.samples[i].p ||
        a.samples[i].q != b.samples[i].q) {
      return false;
    }
  }
  return true;
}

TEST(SimNoise, SameSeedGivesIdenticalOutputAndAnotherSeedDoesNot) {
  SimConfig c;
  c.position_noise = 5e-5;
  c.orientation_noise = 1e-3;
  c.seed = 7;
  const SimResult a = simulate(c);
  const SimResult b = simulate(c);
  EXPECT_TRUE(same_samples(a.trajectory, b.trajectory));
  c.seed = 8;
  const SimResult d = simulate(c);
  EXPECT_FALSE(same_samples(a.trajectory, d.trajectory));
  EXPECT_TRUE(same_samples(a.exact, d.exact));
  EXPECT_EQ(a.trajectory.source, "simulated");
}

TEST(SimNoise, ZeroNoiseIsTheExactStream) {
  const SimResult r = simulate(SimConfig{});
  EXPECT_TRUE(same_samples(r.trajectory, r.exact));
}

}  // namespace
}  // namespace contactid::sim
