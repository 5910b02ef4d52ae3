#include "instrumented_solve.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "block_map.hpp"
#include "contactid/parallel/ordered_sum.hpp"
#include "exact_sample.hpp"
#include "whitened_residual.hpp"

namespace contactid::refinement {
namespace {

// Gauss-Newton steps at most; from the least-squares solution the step is
// below kSettled after 2-3 (only the rim angles make y nonlinear).
constexpr int kMaxSteps = 10;
// A step below this share of every block's std ends the solve (a share of
// the value alone would be rounding-bound on long logs) ...
constexpr double kSettled = 1e-6;
// ... as does one at rounding level (exact data: stds of ~1e-12 m).
constexpr double kRounding = 1e-13;

struct Sums {
  Eigen::MatrixXd M, S, empirical;
  Eigen::VectorXd g;
  std::size_t samples = 0;
};

// The Huber loss' weight rho'(|e|^2) on a whitened residual e: the score is
// w J_Z^T W e, so the model's meat takes w^2.
double huber_weight(double huber_scale, double norm, Eigen::Index rows) {
  if (huber_scale <= 0.0) return 1.0;
  const double a = huber_threshold(huber_scale, rows);
  return norm > a ? a / norm : 1.0;
}

// One sample's share of the sums, over the blocks it touches: computed on
// its own (in parallel), added in sample order (the same sums to the bit).
struct SampleScore {
  std::vector<std::size_t> touched;
  Eigen::MatrixXd M, S;   ///< ZW J_A and w ZW J_Z (ZW = w Z^T W), on the touched blocks
  Eigen::VectorXd score;  ///< w Z^T W e
};

SampleScore score_of(const std::vector<std::size_t>& touched, const Eigen::MatrixXd& ZW,
                     const Eigen::MatrixXd& JA, const Eigen::MatrixXd& JZ, const Eigen::VectorXd& e,
                     double w) {
  return {touched, ZW * JA, w * (ZW * JZ), ZW * e};
}

void add_score(const SampleScore& s, Sums& sums) {
  scatter_add(s.touched, s.M, sums.M);
  scatter_add(s.touched, s.S, sums.S);
  scatter_add(s.touched, s.score * s.score.transpose(), sums.empirical);
  for (std::size_t a = 0; a < s.touched.size(); ++a)
    sums.g(static_cast<Eigen::Index>(s.touched[a])) += s.score(static_cast<Eigen::Index>(a));
  ++sums.samples;
}

SampleScore rows_score(const SampleRows& s, const std::vector<double>& values, double huber_scale) {
  const Eigen::VectorXd y = assemble_y(s.y, values);
  const BlockMap map = block_map(s, values);
  // The rows at the tilt angles' values, as whitened_residual.hpp has
  // them: A + sum_k (g_k - at_k) dA_k, and so b and the instruments' Z.
  Eigen::MatrixXd A = s.A, Z = s.Z;
  Eigen::VectorXd b = s.b;
  for (const TiltColumn& c : s.tilts) {
    const double moved = values[c.block] - c.at;
    A += moved * c.dA;
    b += moved * c.db;
    Z += moved * c.dA_instrument;
  }
  const Eigen::VectorXd e = b - A * y;
  // W = C^-1 with C as the least-squares problem whitens (at the
  // neighbours' pose, free of this sample's noise).
  const Eigen::MatrixXd L = residual_factor(s, y);
  const Eigen::MatrixXd Linv =
      L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(L.rows(), L.cols()));
  const Eigen::MatrixXd W = Linv.transpose() * Linv;
  const double w = huber_weight(huber_scale, (Linv * e).norm(), e.size());
  Eigen::MatrixXd JA = -(A * map.dy), JZ = -(Z * map.dy);
  // An angle's column (block_map puts the angles last): de/dg = db - dA y,
  // and for the instruments the same at the neighbours' pose, which moves
  // with the tilt as the sample's rows do but not with the sample's noise.
  const auto first_tilt = static_cast<Eigen::Index>(map.touched.size() - s.tilts.size());
  for (std::size_t k = 0; k < s.tilts.size(); ++k) {
    const TiltColumn& c = s.tilts[k];
    const Eigen::Index col = first_tilt + static_cast<Eigen::Index>(k);
    JA.col(col) += c.db - c.dA * y;
    JZ.col(col) += c.db_instrument - c.dA_instrument * y;
  }
  return score_of(map.touched, w * (JZ.transpose() * W), JA, JZ, e, w);
}

Sums accumulate(const Problem& problem, const std::vector<double>& values, double huber_scale,
                unsigned threads) {
  const auto nb = static_cast<Eigen::Index>(problem.blocks.size());
  Sums sums{Eigen::MatrixXd::Zero(nb, nb), Eigen::MatrixXd::Zero(nb, nb),
            Eigen::MatrixXd::Zero(nb, nb), Eigen::VectorXd::Zero(nb), 0};
  ordered_sum<SampleScore>(
      problem.samples.size(), threads,
      [&](std::size_t i) { return rows_score(problem.samples[i], values, huber_scale); },
      [&](const SampleScore& s) { add_score(s, sums); });
  // The exact conditions' residuals come whitened (W = I); their instrument
  // is their Jacobian at the pose the neighbours predict, where the weights
  // are taken: the Jacobian at the measured pose moves with the sample's own
  // noise, and so biases the least squares as the rows' A does (c4: the peg
  // and hole radius +0.26 std at 0.05 mm over 100 seeds, docs/accuracy.md).
  Eigen::VectorXd e, at_weight;
  Eigen::MatrixXd JA, JZ;
  for (const ExactSample& s : problem.exact) {
    const std::vector<double> v = exact_block_values(s, values);
    e.resize(s.residuals);
    at_weight.resize(s.residuals);
    // Undefined (or retired) at these values: out, as in the chi-square
    // and the bound.
    if (!whitened_exact_jacobian(s, problem.tilt, v.data(), e.data(), JA) ||
        !whitened_exact_jacobian(s, problem.tilt, v.data(), at_weight.data(), JZ, true))
      continue;
    const double w = huber_weight(huber_scale, e.norm(), e.size());
    add_score(score_of(s.blocks, w * JZ.transpose(), JA, JZ, e, w), sums);
  }
  return sums;
}

}  // namespace

bool instrumentable(const Problem& problem) {
  if (problem.exact.empty() && problem.samples.empty()) return false;
  return std::all_of(problem.samples.begin(), problem.samples.end(),
                     [](const SampleRows& s) {
                       return s.Z.rows() == s.A.rows() && s.Z.cols() == s.A.cols() &&
                              std::all_of(s.tilts.begin(), s.tilts.end(), [](const TiltColumn& c) {
                                return c.dA_instrument.rows() == c.dA.rows() &&
                                       c.dA_instrument.cols() == c.dA.cols() &&
                                       c.db_instrument.size() == c.db.size();
                              });
                     }) &&
         std::all_of(problem.exact.begin(), problem.exact.end(), [](const ExactSample& s) {
           return s.instrumented && std::all_of(s.tilt_slot.begin(), s.tilt_slot.end(),
                                                [](int slot) { return slot < 0; });
         });
}

InstrumentedSolve instrumented_solve(const Problem& problem, std::vector<double>& values,
                                     double huber_scale, unsigned threads) {
  InstrumentedSolve out;
  const auto nb = static_cast<Eigen::Index>(values.size());
  std::vector<double> x = values;
  Sums sums;
  Eigen::MatrixXd Minv;
  bool settled = false;
  for (int step = 0; step <= kMaxSteps; ++step) {
    sums = accumulate(problem, x, huber_scale, threads);
    // Rows and columns scaled to a unit diagonal: the blocks mix metres and
    // radians, and the rank is judged on the scaled matrix.
    Eigen::VectorXd d = sums.M.diagonal().cwiseAbs().cwiseSqrt();
    for (Eigen::Index b = 0; b < nb; ++b) d(b) = d(b) > 0.0 ? 1.0 / d(b) : 1.0;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(d.asDiagonal() * sums.M * d.asDiagonal());
    if (lu.rank() < nb) {
      out.reason = "the instruments do not determine every block (rank " +
                   std::to_string(lu.rank()) + " of " + std::to_string(nb) + ")";
      return out;
    }
    Minv = d.asDiagonal() * lu.inverse() * d.asDiagonal();
    if (settled) break;
    if (step == kMaxSteps) {
      out.reason =
          "the instrumented step did not settle in " + std::to_string(kMaxSteps) + " steps";
      return out;
    }
    const Eigen::VectorXd delta = -(Minv * sums.g);
    if (!delta.allFinite()) {
      out.reason = "the instrumented step is not finite";
      return out;
    }
    const Eigen::VectorXd variance = (Minv * sums.S * Minv.transpose()).diagonal();
    settled = true;
    for (Eigen::Index b = 0; b < nb; ++b) {
      double& v = x[static_cast<std::size_t>(b)];
      const double sd = std::sqrt(std::max(0.0, variance(b)));
      settled = settled && (std::abs(delta(b)) < kSettled * sd ||
                            std::abs(delta(b)) < kRounding * (1.0 + std::abs(v)));
      v += delta(b);
    }
    out.iterations = step + 1;
    // One more pass after the last step: the sums there give the covariance.
  }
  out.covariance = Minv * sums.S * Minv.transpose();
  // Clustered by sample, with the small-sample factor of the two-pass
  // (solve.hpp): g / (g - k).
  const double g = static_cast<double>(sums.samples);
  const double factor = g > static_cast<double>(nb) ? g / (g - static_cast<double>(nb)) : 1.0;
  out.empirical = factor * Minv * sums.empirical * Minv.transpose();
  out.solved = out.covariance.allFinite() && out.empirical.allFinite();
  if (!out.solved) {
    out.reason = "the instrumented covariance is not finite";
    return out;
  }
  values = x;
  return out;
}

}  // namespace contactid::refinement
