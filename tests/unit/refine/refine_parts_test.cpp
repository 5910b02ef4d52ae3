// The parts the refinement's weighting stands on: the pose predicted from a
// sample's neighbours (independent of the sample's own noise), and the rows'
// second-order shift under orientation noise, against a Monte Carlo mean,
// and the covariance their curvature adds, against a Monte Carlo second moment.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <random>

#include "contactid/segment/state_rows.hpp"
#include "neighbour_pose.hpp"
#include "noisy_insertion.hpp"
#include "peg_support.hpp"
#include "refine_problem.hpp"
#include "refine_support.hpp"

namespace contactid::test {
namespace {

PoseMatrix pose_at(double t, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  PoseMatrix m;
  m.t = t;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.rotation.data()) = R;
  Eigen::Map<Eigen::Vector3d>(m.position.data()) = p;
  return m;
}

// Position a cubic in t; orientation a rotation at constant rate about a
// fixed axis (its rotation vector relative to any sample is linear in t).
std::vector<PoseMatrix> smooth_motion(std::size_t n) {
  std::vector<PoseMatrix> out;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.02 * static_cast<double>(i);
    const Eigen::Vector3d p(0.3 + 0.1 * t - 0.2 * t * t + 0.05 * t * t * t, 0.05 - 0.3 * t,
                            0.1 + 0.02 * t * t);
    out.push_back(pose_at(t, Eigen::AngleAxisd(0.2 + 0.4 * t, axis).toRotationMatrix(), p));
  }
  return out;
}

TEST(NeighbourPose, ReproducesASmoothMotionFromTheNeighboursAlone) {
  std::vector<PoseMatrix> poses = smooth_motion(40);
  const PoseMatrix truth = poses[20];
  // The sample itself is far off: a prediction that used it would show it.
  poses[20].position[0] += 0.01;
  poses[20].rotation[1] += 0.01;
  const PoseMatrix predicted = refinement::neighbour_pose(poses, 20);
  EXPECT_EQ(predicted.t, truth.t);
  EXPECT_LT((predicted.p() - truth.p()).norm(), 1e-12);
  EXPECT_LT((predicted.R() - truth.R()).norm(), 1e-12);
}

TEST(NeighbourPose, SkipsExcludedSamplesAndUsesOneSideAtTheEnds) {
  std::vector<PoseMatrix> poses = smooth_motion(40);
  poses[19].excluded = true;
  poses[19].position[2] += 1.0;
  EXPECT_LT((refinement::neighbour_pose(poses, 20).p() - poses[20].p()).norm(), 1e-11);
  // The first sample: 4 after it only, fewer than 5 neighbours, so its own pose.
  poses[0].position[1] += 0.5;
  EXPECT_EQ(refinement::neighbour_pose(poses, 0).p(), poses[0].p());
  // The third: 2 before, 4 after.
  const std::vector<PoseMatrix> clean = smooth_motion(40);
  EXPECT_LT((refinement::neighbour_pose(clean, 2).p() - clean[2].p()).norm(), 1e-11);
}

// Antithetic pairs (+delta, -delta) cancel the first-order term exactly, so the Monte
// Carlo error of the mean shift is of the order of the shift over sqrt(pairs).
// The noise is F z, z standard normal (6: position, then world-frame
// rotation vector).
void expect_shift_matches_monte_carlo(const StateModel& state, const PoseMatrix& pose,
                                      const Eigen::Matrix<double, 6, 6>& F) {
  SCOPED_TRACE(state.name);
  constexpr int kPairs = 20000;
  const RowNoiseShift shift = pose_noise_shift(state, pose, F);
  ASSERT_TRUE(shift.valid);
  const StateRows base = state_rows(state, std::span<const PoseMatrix>(&pose, 1));
  Eigen::MatrixXd mean_A = Eigen::MatrixXd::Zero(base.A.rows(), base.A.cols());
  Eigen::VectorXd mean_b = Eigen::VectorXd::Zero(base.b.size());
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < kPairs; ++k) {
    Eigen::Matrix<double, 6, 1> z;
    for (int a = 0; a < 6; ++a) z(a) = normal(rng);
    const Eigen::Matrix<double, 6, 1> delta = F * z;
    const Eigen::Vector3d w = delta.tail<3>();
    for (double sign : {1.0, -1.0}) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(w.norm(), sign * w.normalized()).toRotationMatrix() * pose.R();
      const PoseMatrix moved = pose_at(pose.t, R, pose.p() + sign * delta.head<3>());
      const StateRows rows = state_rows(state, std::span<const PoseMatrix>(&moved, 1));
      ASSERT_EQ(rows.A.rows(), base.A.rows());
      mean_A += rows.A - base.A;
      mean_b += rows.b - base.b;
    }
  }
  mean_A /= 2.0 * kPairs;
  mean_b /= 2.0 * kPairs;
  const double scale = shift.A.norm() + shift.b.norm();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT((mean_A - shift.A).norm() + (mean_b - shift.b).norm(), 0.03 * scale);
}

TEST(PoseNoiseShift, IsTheMonteCarloMeanOfTheRowsUnderTheNoise) {
  // A peg tilted 3 deg (the end of an uprighting), where the lowest rim
  // point turns fastest with the orientation.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-3.0 * sim::kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(3.141592653589793, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const PoseMatrix pose = pose_at(0.0, R, Eigen::Vector3d(0.3, 0.05, 0.15));
  // Isotropic and independent: 0.5 mm, 0.003 rad, well inside the
  // second-order regime.
  Eigen::Matrix<double, 6, 1> stds;
  stds << 5e-4, 5e-4, 5e-4, 3e-3, 3e-3, 3e-3;
  const Eigen::Matrix<double, 6, 6> isotropic = stds.asDiagonal();
  // Correlated, as encoder noise through an arm: a random factor of the same size.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> correlated;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) correlated(i, j) = stds(i) * normal(rng) / std::sqrt(6.0);
  for (const Eigen::Matrix<double, 6, 6>* F :
       {&isotropic, static_cast<const Eigen::Matrix<double, 6, 6>*>(&correlated)}) {
    expect_shift_matches_monte_carlo(c1_tangent(), pose, *F);
    expect_shift_matches_monte_carlo(c2_tangent(), pose, *F);
    expect_shift_matches_monte_carlo(c23_tangent(), pose, *F);
  }
}

// Near upright, c23's rim and wall rows move alike under orientation noise,
// and what tells them apart is the rows' curvature in the pose: with 5 um of
// position noise and 0.05 deg of orientation noise the first-order covariance
// alone makes E[e^T C^-1 e] per row 3.7 at 2 deg of tilt (measured). With
// the curvature's part it is 1: Monte Carlo at the exact poses of an
// uprighting, the rows' mean shift under the noise taken out as the
// refinement takes it out.
TEST(CurvatureCovariance, CompletesTheRowsCovarianceNearUpright) {
  const sim::SimResult sim = sim::simulate(exact_config(1));
  const EstimationResult est = estimate_labelled({sim.trajectory}, labelled_options());
  const std::vector<PoseMatrix> poses = to_matrices(sim.trajectory);
  const StateModel state = c23_tangent();
  const StateEstimate* c23 = nullptr;
  for (const StateEstimate& e : est.states)
    if (e.state == "c23") c23 = &e;
  ASSERT_NE(c23, nullptr);
  const StateLayout layout = state_layout(state, c23->segments.size());
  const Segment& segment = est.segments[c23->segments[0]];
  Eigen::VectorXd y(static_cast<Eigen::Index>(layout.globals.size() + layout.locals.size()));
  for (std::size_t g = 0; g < layout.globals.size(); ++g)
    y(static_cast<Eigen::Index>(g)) = c23->solution.x(static_cast<Eigen::Index>(g));
  for (std::size_t l = 0; l < layout.locals.size(); ++l)
    y(static_cast<Eigen::Index>(layout.globals.size() + l)) =
        c23->solution.x(static_cast<Eigen::Index>(layout.local_column(0, l)));
  const double sp = 5e-6, so = 0.05 * sim::kDeg;
  Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Zero();
  F.diagonal() << sp, sp, sp, so, so, so;
  const StateColumns columns = state_columns(state);
  std::vector<ContactRows> scratch;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  int tested = 0, near_upright = 0;
  for (std::size_t i = segment.first; i <= segment.last; i += 5) {
    const PoseMatrix& pose = poses[i];
    const double tilt = std::acos(std::min(1.0, std::abs(pose.R()(2, 2)))) / sim::kDeg;
    if (tilt > 4.0) continue;
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    rows_at_pose(state, columns, pose, scratch, A, b);
    const Eigen::VectorXd e0 = b - A * y;
    const Eigen::MatrixXd first =
        residual_covariance(state, pose, y, PoseNoise{sp, so, 0}, A.rows());
    const Eigen::MatrixXd curvature =
        refinement::curvature_covariance(state, columns, pose, F, y, scratch);
    ASSERT_EQ(curvature.rows(), A.rows());
    const RowNoiseShift shift = pose_noise_shift(state, pose, F);
    ASSERT_TRUE(shift.valid);
    const Eigen::VectorXd mean = shift.b - shift.A * y;
    const Eigen::LLT<Eigen::MatrixXd> first_only(first), both(first + curvature);
    constexpr int kDraws = 2000;
    double q_first = 0.0, q_both = 0.0;
    for (int d = 0; d < kDraws; ++d) {
      Eigen::Matrix<double, 6, 1> z;
      for (int a = 0; a < 6; ++a) z(a) = normal(rng);
      rows_at_pose(state, columns, moved_along(pose, F * z), scratch, A, b);
      const Eigen::VectorXd e = b - A * y - e0 - mean;
      q_first += first_only.matrixL().solve(e).squaredNorm();
      q_both += both.matrixL().solve(e).squaredNorm();
    }
    const double per_row = static_cast<double>(kDraws * e0.size());
    SCOPED_TRACE(testing::Message() << "sample " << i << ", tilt " << tilt << " deg");
    // The Monte Carlo error of each ratio is ~1.6%.
    EXPECT_NEAR(q_both / per_row, 1.0, 0.08);
    if (tilt < 3.0) {
      EXPECT_GT(q_first / per_row, 1.8);
      ++near_upright;
    }
    ++tested;
  }
  EXPECT_GE(tested, 5);
  EXPECT_GE(near_upright, 2);  // where the first order alone falls short
}

// Each segment's samples (rows, weights, noise moments) are built in pieces
// on several threads and taken in sample order, so the problem is the same
// to the bit for any number, and so is the refinement. At 200 Hz the three
// insertions' segments are 300-700 samples: two or three pieces each.
TEST(BuildProblem, TheSameOnAnyNumberOfThreads) {
  const sim::SimResult s = sim::simulate(noisy_insertion(2, 3, 200.0));
  const EstimationResult start = estimate_labelled({s.trajectory}, labelled_options());
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(s.trajectory)};
  const PoseNoise noise = default_noise();
  Eigen::Matrix<double, 6, 6> sigma = Eigen::Matrix<double, 6, 6>::Zero();
  sigma.diagonal() << Eigen::Vector3d::Constant(noise.position_std * noise.position_std),
      Eigen::Vector3d::Constant(noise.orientation_std * noise.orientation_std);
  const PoseCovarianceAt covariance = [&](std::size_t, std::size_t) { return sigma; };
  RefinementOptions options = refinement_options();
  const refinement::Problem one =
      refinement::build_problem(tangent_states(), poses, start, covariance, options);
  ASSERT_GT(one.samples.size(), 3000u);
  const RefinementResult refined_one = refine(tangent_states(), poses, start, noise, options);
  ASSERT_TRUE(refined_one.identifiable) << refined_one.reason;
  for (unsigned threads : {2u, 3u}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    options.threads = threads;
    const refinement::Problem many =
        refinement::build_problem(tangent_states(), poses, start, covariance, options);
    ASSERT_EQ(many.samples.size(), one.samples.size());
    EXPECT_EQ(many.boundary_samples_left_out, one.boundary_samples_left_out);
    for (std::size_t k = 0; k < one.samples.size(); ++k) {
      const refinement::SampleRows &a = one.samples[k], &b = many.samples[k];
      ASSERT_TRUE(a.A == b.A && a.b == b.b && a.Z == b.Z && a.curvature == b.curvature)
          << "sample " << k;
      for (std::size_t j = 0; j < 6; ++j)
        ASSERT_TRUE(a.dA[j] == b.dA[j] && a.db[j] == b.db[j]) << "sample " << k << ", axis " << j;
      ASSERT_EQ(a.y.size(), b.y.size());
      for (std::size_t c = 0; c < a.y.size(); ++c)
        ASSERT_TRUE(a.y[c].kind == b.y[c].kind && a.y[c].block == b.y[c].block &&
                    a.y[c].centre == b.y[c].centre && a.y[c].radius == b.y[c].radius);
    }
    const RefinementResult refined = refine(tangent_states(), poses, start, noise, options);
    EXPECT_EQ(refined.iterations, refined_one.iterations);
    EXPECT_EQ(refined.chi2, refined_one.chi2);
    for (const auto& [name, p] : refined_one.parameters) {
      EXPECT_EQ(refined.parameters.at(name).value, p.value) << name;
      EXPECT_EQ(refined.parameters.at(name).std, p.std) << name;
    }
  }
}

}  // namespace
}  // namespace contactid::test
