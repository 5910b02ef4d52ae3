#include "crlb.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "block_map.hpp"
#include "contactid/parallel/ordered_sum.hpp"
#include "exact_sample.hpp"
#include "whitened_residual.hpp"

namespace contactid::refinement {

Eigen::MatrixXd residual_factor(const SampleRows& s, const Eigen::VectorXd& y) {
  Eigen::MatrixXd D(s.A.rows(), 6);
  for (std::size_t k = 0; k < 6; ++k) D.col(static_cast<Eigen::Index>(k)) = s.db[k] - s.dA[k] * y;
  Eigen::MatrixXd C = D * D.transpose();
  if (s.curvature.size() != 0) C += s.curvature;
  C.diagonal() *= 1.0 + kCovarianceFloor;
  return Eigen::LLT<Eigen::MatrixXd>(C).matrixL();
}

namespace {

// A sample's J^T J over the blocks it touches.
struct SampleInformation {
  std::vector<std::size_t> touched;
  Eigen::MatrixXd JtJ;
};

SampleInformation information_of(const SampleRows& s, const std::vector<double>& values) {
  const Eigen::VectorXd y = assemble_y(s.y, values);
  const Eigen::MatrixXd L = residual_factor(s, y);
  // e = b + sum_k (g_k - at_k) (db_k - dA_k y) - A y over the touched blocks.
  const BlockMap map = block_map(s, values);
  Eigen::MatrixXd A_at = s.A;
  for (const TiltColumn& c : s.tilts) A_at += (values[c.block] - c.at) * c.dA;
  Eigen::MatrixXd G = -(A_at * map.dy);
  for (std::size_t k = 0; k < s.tilts.size(); ++k) {
    const auto col = static_cast<Eigen::Index>(map.touched.size() - s.tilts.size() + k);
    G.col(col) += s.tilts[k].db - s.tilts[k].dA * y;
  }
  const Eigen::MatrixXd J = L.triangularView<Eigen::Lower>().solve(G);
  return {map.touched, J.transpose() * J};
}

}  // namespace

Information fisher_information(const Problem& problem, const std::vector<double>& values,
                               double condition_limit, unsigned threads) {
  const auto nb = static_cast<Eigen::Index>(problem.blocks.size());
  Information info;
  info.fisher = Eigen::MatrixXd::Zero(nb, nb);
  ordered_sum<SampleInformation>(
      problem.samples.size(), threads,
      [&](std::size_t i) { return information_of(problem.samples[i], values); },
      [&](const SampleInformation& s) { scatter_add(s.touched, s.JtJ, info.fisher); });
  // The exact conditions' information is taken at the pose the neighbours
  // predict, free of the sample's own noise: at its noisy pose the contact
  // point runs along a closely conforming rim with the noise (the peg's c2:
  // R_h - r = 0.1 r), which looks like leverage on the circle but carries no
  // information about it. Three insertions, seed 5: the centre's bound is
  // 0.0037 mm at the noisy poses, 0.0048 at the true ones, 0.0045 here; one
  // heading, across it: 0.0071, 0.37, 0.015, against an RMS error of 0.013.
  for (const ExactSample& e : problem.exact) {
    Eigen::VectorXd r(e.residuals);
    Eigen::MatrixXd J;
    if (!whitened_exact_jacobian(e, problem.tilt, exact_block_values(e, values).data(), r.data(), J,
                                 true))
      continue;
    scatter_add(e.blocks, J.transpose() * J, info.fisher);
  }
  // Column scaling makes the condition number independent of units (an angle
  // block against a length block).
  const Eigen::VectorXd diag = info.fisher.diagonal();
  Eigen::VectorXd scale(nb);
  for (Eigen::Index i = 0; i < nb; ++i) scale(i) = diag(i) > 0 ? 1.0 / std::sqrt(diag(i)) : 0.0;
  const Eigen::MatrixXd scaled = scale.asDiagonal() * info.fisher * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(nb - 1);
  info.condition_number =
      lo > 0 && hi > 0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
  {
    std::ostringstream dir;
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    bool first = true;
    for (Eigen::Index i = 0; i < nb; ++i)
      if (std::abs(v(i)) > 0.1) {
        dir << (first ? "" : " + ") << std::setprecision(2) << v(i) << "*"
            << problem.blocks[static_cast<std::size_t>(i)].name;
        first = false;
      }
    info.weakest_direction = dir.str();
  }
  if (!(info.condition_number <= condition_limit)) return info;
  // Inverse through the scaled eigen-decomposition (already computed, and
  // symmetric positive definite here).
  const Eigen::MatrixXd inv_scaled = eig.eigenvectors() *
                                     eig.eigenvalues().cwiseInverse().asDiagonal() *
                                     eig.eigenvectors().transpose();
  info.covariance = scale.asDiagonal() * inv_scaled * scale.asDiagonal();
  return info;
}

}  // namespace contactid::refinement
