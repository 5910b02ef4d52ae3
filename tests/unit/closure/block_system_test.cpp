// The state systems stored by row blocks against their dense form, and the
// solvers on them against from-scratch dense references (plain SVD least
// squares, the IV normal equations, the clustered sandwich written out):
// the estimation over many segments solves the blocks and never forms A.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <map>
#include <numeric>

#include "contactid/sim/simulate.hpp"
#include "contactid/solve/solve.hpp"
#include "noisy_insertion.hpp"
#include "peg_support.hpp"

namespace contactid::test {
namespace {

struct Phases {
  std::vector<std::vector<PoseMatrix>> poses;
  std::vector<SegmentPoses> segments;
};

// The noisy c23 (or other) phases of three insertions, each its own segment
// with its own sample ids.
Phases noisy_phases(const std::string& label, std::uint64_t seed = 3) {
  const auto sim = sim::simulate(noisy_insertion(seed, 3));
  Phases out;
  out.poses = phase_poses(sim.trajectory, sim, label);
  std::size_t id = 0;
  for (const auto& p : out.poses) {
    out.segments.push_back({p, id});
    id += p.size();
  }
  return out;
}

// What a dense and a block system share: b and each row's bookkeeping.
template <class System>
void expect_same_rows(const System& got, const System& want) {
  EXPECT_EQ(got.b, want.b);
  EXPECT_EQ(got.row_kind, want.row_kind);
  EXPECT_EQ(got.row_sample, want.row_sample);
  EXPECT_EQ(got.unknowns, want.unknowns);
}

void expect_same_system(const LinearSystem& a, const LinearSystem& b) {
  ASSERT_EQ(a.A.rows(), b.A.rows());
  ASSERT_EQ(a.A.cols(), b.A.cols());
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.Z, b.Z);
  expect_same_rows(a, b);
}

void expect_same_blocks(const BlockSystem& got, const BlockSystem& want) {
  EXPECT_EQ(got.cols, want.cols);
  EXPECT_EQ(got.instruments, want.instruments);
  expect_same_rows(got, want);
  ASSERT_EQ(got.blocks.size(), want.blocks.size());
  for (std::size_t k = 0; k < want.blocks.size(); ++k) {
    EXPECT_EQ(got.blocks[k].first, want.blocks[k].first);
    EXPECT_EQ(got.blocks[k].columns, want.blocks[k].columns);
    EXPECT_EQ(got.blocks[k].A, want.blocks[k].A);
    EXPECT_EQ(got.blocks[k].Z, want.blocks[k].Z);
  }
}

double relative(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  return (got - want).norm() / want.norm();
}

// The cluster-robust sandwich with CR1, every sum over all rows and columns.
Eigen::MatrixXd reference_sandwich(const LinearSystem& s, const Eigen::MatrixXd& scores,
                                   const Eigen::MatrixXd& bread, const Eigen::VectorXd& e) {
  const Eigen::Index n = s.A.cols();
  std::map<int, Eigen::VectorXd> by_sample;
  for (Eigen::Index i = 0; i < s.A.rows(); ++i) {
    auto [it, fresh] =
        by_sample.emplace(s.row_sample[static_cast<std::size_t>(i)], Eigen::VectorXd::Zero(n));
    it->second += scores.row(i).transpose() * e(i);
  }
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n, n);
  for (const auto& [sample, score] : by_sample) meat += score * score.transpose();
  const double g = static_cast<double>(by_sample.size()), m = static_cast<double>(s.A.rows());
  return g / (g - 1) * (m - 1) / (m - static_cast<double>(n)) * bread * meat * bread.transpose();
}

double scaled_condition(const Eigen::MatrixXd& A) {
  const Eigen::MatrixXd As = A * A.colwise().norm().cwiseInverse().asDiagonal();
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(As).singularValues();
  return s(0) / s(s.size() - 1);
}

TEST(BlockSystem, AStateOverSegmentsIsItsDenseSystemByBlocks) {
  for (const char* label : {"c1", "c2", "c23"}) {
    SCOPED_TRACE(label);
    const Phases ph = noisy_phases(label);
    const StateModel state = std::string(label) == "c1"   ? c1_tangent()
                             : std::string(label) == "c2" ? c2_tangent()
                                                          : c23_tangent();
    for (const Instruments z : {Instruments::made, Instruments::omitted}) {
      const LinearSystem dense = build_state_system(state, ph.segments, z);
      const BlockSystem blocks = build_state_blocks(state, ph.segments, z);
      expect_same_system(dense_system(blocks), dense);
      // Blocks stay within a segment's columns and the globals: far fewer
      // values than the dense matrix (3 segments here; a log has dozens).
      std::size_t stored = 0;
      for (const auto& b : blocks.blocks) {
        stored += static_cast<std::size_t>(b.A.size());
        EXPECT_LE(b.columns.size(),
                  state.global_parameters().size() + state.local_unknowns().size() * 2)
            << label;
      }
      if (!state.local_unknowns().empty()) {
        EXPECT_LT(stored, static_cast<std::size_t>(dense.A.size()) * 3 / 4) << label;
      }
      // The same blocks whichever way the system was made.
      expect_same_blocks(block_system(dense), blocks);
    }
  }
}

// The report's per-window estimates build each window from its segment's
// rows evaluated once: every window, at the segment's ends (where a row's
// instrument has one neighbour) and inside, must be the system built from
// the window's own poses, to the bit.
TEST(BlockSystem, AWindowOfRowsEvaluatedOnceIsTheWindowBuiltFromItsPoses) {
  const std::map<std::string, StateModel> states{
      {"c1", c1_tangent()}, {"c2", c2_tangent()}, {"c23", c23_tangent()}};
  std::size_t windows = 0;
  for (const char* label : {"c1", "c2", "c23"}) {
    const Phases ph = noisy_phases(label);
    const std::span<const PoseMatrix> run = ph.poses[1];
    const std::size_t n = run.size(), id = ph.segments[1].first_sample_id;
    ASSERT_GT(n, 40u) << label;
    for (const auto& [name, state] : states) {  // a model on others' poses too
      const StateRowsAlong along(state, run);
      EXPECT_EQ(along.samples(), n);
      for (const Instruments z : {Instruments::made, Instruments::omitted})
        for (const std::size_t W : {std::size_t{1}, std::size_t{2}, std::size_t{30}, n})
          for (std::size_t first = 0; first + W <= n; first += first + W + 7 >= n ? 1 : 7) {
            const SegmentPoses own{run.subspan(first, W), id + first};
            expect_same_blocks(
                build_state_blocks(state, along, first, W, id + first, z),
                build_state_blocks(state, std::span<const SegmentPoses>(&own, 1), z));
            ++windows;
          }
    }
  }
  EXPECT_GT(windows, 1000u);
}

TEST(BlockSystem, RowsEvaluatedOnceRefuseOtherStatesAndSamplesPastThem) {
  const Phases ph = noisy_phases("c23");
  const std::span<const PoseMatrix> run = ph.poses[0];
  const StateRowsAlong along(c23_tangent(), run);
  EXPECT_THROW(build_state_blocks(c1_tangent(), along, 0, 5, 0), std::invalid_argument);
  EXPECT_THROW(build_state_blocks(c23_tangent(), along, run.size() - 4, 5, 0),
               std::invalid_argument);
  EXPECT_THROW(build_state_blocks(c23_tangent(), along, run.size() + 1, 0, 0),
               std::invalid_argument);
  EXPECT_NO_THROW(build_state_blocks(c23_tangent(), along, run.size() - 5, 5, 0));
}

TEST(BlockSystem, ColumnsProductsAndSubsetsMatchTheDenseOnes) {
  const Phases ph = noisy_phases("c23");
  const LinearSystem dense = build_state_system(c23_tangent(), ph.segments);
  const BlockSystem blocks = build_state_blocks(c23_tangent(), ph.segments);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(dense.A.cols(), -1.0, 2.0);
  EXPECT_LT((times(blocks, x) - dense.A * x).norm(), 1e-14 * (dense.A * x).norm());

  std::vector<Eigen::Index> odd;
  for (Eigen::Index j = 1; j < dense.A.cols(); j += 2) odd.push_back(j);
  const LinearSystem subset = dense_system(with_columns(blocks, odd));
  EXPECT_EQ(subset.A, dense.A(Eigen::all, odd));
  EXPECT_EQ(subset.Z, dense.Z(Eigen::all, odd));
  EXPECT_EQ(subset.b, dense.b);
  for (std::size_t q = 0; q < odd.size(); ++q)
    EXPECT_EQ(subset.unknowns[q], dense.unknowns[static_cast<std::size_t>(odd[q])]);
  EXPECT_EQ(dense_columns(blocks, odd), dense.A(Eigen::all, odd));
  const std::vector<Eigen::Index> unsorted{2, 1};
  EXPECT_THROW(with_columns(blocks, unsorted), std::invalid_argument);
}

TEST(BlockSystem, LeastSquaresAndIvOverSegmentsMatchDenseReferences) {
  const Phases ph = noisy_phases("c23");
  const LinearSystem dense = build_state_system(c23_tangent(), ph.segments);
  const BlockSystem blocks = build_state_blocks(c23_tangent(), ph.segments);
  const Eigen::MatrixXd& A = dense.A;
  const Eigen::MatrixXd& Z = dense.Z;

  SolveOptions ls;
  ls.estimator = Estimator::ls;
  ls.max_regressor_noise_share = 1e9;  // the gate is not what is compared
  const Solution got = solve_system(blocks, ls);
  ASSERT_TRUE(got.identifiable) << got.reason;
  const Eigen::VectorXd x = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(dense.b);
  EXPECT_LT(relative(got.x, x), 1e-9);
  const Eigen::MatrixXd AtA_inv = (A.transpose() * A).inverse();
  EXPECT_LT(relative(got.covariance, reference_sandwich(dense, A, AtA_inv, dense.b - A * x)), 1e-8);
  EXPECT_NEAR(got.condition_number, scaled_condition(A), 1e-9 * got.condition_number);
  EXPECT_EQ(got.covariance_method, "cluster-robust");

  SolveOptions iv = ls;
  iv.estimator = Estimator::iv;
  const Solution giv = solve_system(blocks, iv);
  ASSERT_TRUE(giv.identifiable) << giv.reason;
  const Eigen::MatrixXd ZtA_inv = (Z.transpose() * A).inverse();
  const Eigen::VectorXd xiv = ZtA_inv * (Z.transpose() * dense.b);
  EXPECT_LT(relative(giv.x, xiv), 1e-9);
  EXPECT_LT(relative(giv.covariance, reference_sandwich(dense, Z, ZtA_inv, dense.b - A * xiv)),
            1e-8);

  // The gain of a right-hand side: IV's (Z^T A)^-1 Z^T rhs.
  const Eigen::MatrixXd rhs = A.leftCols(2);
  EXPECT_LT(relative(estimate_gain(blocks, iv, rhs), ZtA_inv * (Z.transpose() * rhs)), 1e-9);
  EXPECT_LT(relative(estimate_gain(blocks, ls, rhs), AtA_inv * (A.transpose() * rhs)), 1e-9);

  // A dense system is solved through its blocks: the very same answer.
  const Solution through_dense = solve_system(dense, iv);
  EXPECT_EQ(through_dense.x, giv.x);
  EXPECT_EQ(through_dense.covariance, giv.covariance);
}

TEST(BlockSystem, ExactColumnsCountTheZerosOutsideTheirBlocks) {
  // Column 0 is 1 in every row (exact), column 1 is 1 in the first half and
  // absent (0) in the second (not exact: two values in one row kind), column
  // 2 is noisy, column 3 is 0 in every row but one (not exact).
  LinearSystem s;
  const Eigen::Index m = 600;
  s.A = Eigen::MatrixXd::Zero(m, 4);
  s.A.col(0).setOnes();
  s.A.col(1).head(m / 2).setOnes();
  s.A.col(2) = Eigen::VectorXd::LinSpaced(m, 0.0, 1.0).array().sin();
  s.A(m - 1, 3) = 1.0;
  s.b = Eigen::VectorXd::Ones(m);
  s.row_kind.assign(static_cast<std::size_t>(m), 0);
  s.row_sample.resize(static_cast<std::size_t>(m));
  std::iota(s.row_sample.begin(), s.row_sample.end(), 0);
  s.unknowns = {"a", "b", "c", "d"};
  const BlockSystem blocks = block_system(s);
  EXPECT_GT(blocks.blocks.size(), 1u);
  EXPECT_EQ(exact_columns(blocks), (std::vector<bool>{true, false, false, false}));
  // Two kinds: column 1 is 1 in every row of kind 0 and absent in kind 1.
  for (Eigen::Index i = m / 2; i < m; ++i) s.row_kind[static_cast<std::size_t>(i)] = 1;
  EXPECT_EQ(exact_columns(s), (std::vector<bool>{true, true, false, false}));
}

}  // namespace
}  // namespace contactid::test
