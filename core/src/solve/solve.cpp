#include "contactid/solve/solve.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "row_blocks.hpp"

namespace contactid {

double Solution::std_of(std::size_t i) const {
  if (!identifiable) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(std::max(0.0, covariance(i, i)));
}

int Solution::index_of(const std::string& unknown) const {
  auto it = std::find(unknowns.begin(), unknowns.end(), unknown);
  return it == unknowns.end() ? -1 : static_cast<int>(it - unknowns.begin());
}

std::string describe_direction(const Eigen::VectorXd& direction,
                               const std::vector<std::string>& unknowns) {
  const double top = direction.cwiseAbs().maxCoeff();
  const double sign =
      direction(static_cast<Eigen::Index>(
          std::max_element(direction.data(), direction.data() + direction.size(),
                           [](double a, double b) { return std::abs(a) < std::abs(b); }) -
          direction.data())) < 0
          ? -1.0
          : 1.0;
  std::string out;
  for (Eigen::Index j = 0; j < direction.size(); ++j) {
    const double c = sign * direction(j);
    if (std::abs(c) < 0.1 * top) continue;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g*", std::abs(c));
    if (!out.empty())
      out += c < 0 ? " - " : " + ";
    else if (c < 0)
      out += "-";
    out += buf + unknowns[static_cast<std::size_t>(j)];
  }
  return out;
}

namespace {

// R^2 of residuals e with the total sum of squares centred per row kind.
double centred_r2_of(const Eigen::VectorXd& b, const std::vector<int>& row_kind,
                     const Eigen::VectorXd& e) {
  std::map<int, std::pair<double, int>> sums;  // kind -> (sum, count)
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    auto& s = sums[row_kind[static_cast<std::size_t>(i)]];
    s.first += b(i);
    s.second += 1;
  }
  double sst = 0, ssr = 0;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    const auto& s = sums[row_kind[static_cast<std::size_t>(i)]];
    const double d = b(i) - s.first / s.second;
    sst += d * d;
    ssr += e(i) * e(i);
  }
  if (!(sst > 0)) return ssr == 0 ? 1.0 : -std::numeric_limits<double>::infinity();
  return 1.0 - ssr / sst;
}

}  // namespace

double centred_r2(const LinearSystem& sys, const Eigen::VectorXd& x) {
  return centred_r2_of(sys.b, sys.row_kind, sys.b - sys.A * x);
}

double centred_r2(const BlockSystem& sys, const Eigen::VectorXd& x) {
  return centred_r2_of(sys.b, sys.row_kind, sys.b - times(sys, x));
}

std::vector<bool> exact_columns(const LinearSystem& sys) {
  return exact_columns(block_system(sys));
}

std::vector<bool> exact_columns(const BlockSystem& sys) {
  const auto k = static_cast<std::size_t>(sys.cols);
  // Rows outside a column's blocks hold zeros there: they count as values
  // of the column too.
  std::vector<double> scale(k, 1.0);
  for (const auto& block : sys.blocks)
    for (std::size_t q = 0; q < block.columns.size(); ++q) {
      auto& s = scale[static_cast<std::size_t>(block.columns[q])];
      s = std::max(s, block.A.col(static_cast<Eigen::Index>(q)).cwiseAbs().maxCoeff());
    }
  struct Seen {
    std::size_t count = 0;
    double first = 0.0;
    bool same = true;
  };
  std::map<int, std::pair<std::size_t, std::vector<Seen>>> kinds;  // kind -> (rows, per column)
  for (int kind : sys.row_kind) {
    auto& entry = kinds[kind];
    ++entry.first;
    entry.second.resize(k);
  }
  for (const auto& block : sys.blocks)
    for (Eigen::Index r = 0; r < block.count(); ++r) {
      auto& seen = kinds[sys.row_kind[static_cast<std::size_t>(block.first + r)]].second;
      for (std::size_t q = 0; q < block.columns.size(); ++q) {
        const auto j = static_cast<std::size_t>(block.columns[q]);
        const double v = block.A(r, static_cast<Eigen::Index>(q));
        Seen& c = seen[j];
        if (c.count++ == 0)
          c.first = v;
        else if (std::abs(c.first - v) > 1e-12 * scale[j])
          c.same = false;
      }
    }
  std::vector<bool> exact(k, true);
  for (const auto& [kind, entry] : kinds)
    for (std::size_t j = 0; j < k; ++j) {
      const Seen& c = entry.second[j];
      const bool zeros_too = c.count > 0 && c.count < entry.first;
      if (!c.same || (zeros_too && std::abs(c.first) > 1e-12 * scale[j])) exact[j] = false;
    }
  return exact;
}

namespace {

// Mixed LS-TLS on the unscaled system; falls back to LS (returns false) when
// the TLS problem is nongeneric.
bool mixed_ls_tls(const BlockSystem& sys, Eigen::VectorXd& x) {
  const auto exact = exact_columns(sys);
  std::vector<Eigen::Index> order;
  for (Eigen::Index j = 0; j < sys.cols; ++j)
    if (exact[j]) order.push_back(j);
  const auto n1 = static_cast<Eigen::Index>(order.size());
  for (Eigen::Index j = 0; j < sys.cols; ++j)
    if (!exact[j]) order.push_back(j);
  const Eigen::Index n = sys.cols, n2 = n - n1;
  if (n2 == 0) return false;

  // The R factor of [A b] with the exact columns first: the QR of the
  // blockwise factor T of [A b] with its columns so permuted (T^T T =
  // [A b]^T [A b], so both have the same R up to the signs of its rows).
  const Eigen::MatrixXd T = solve_detail::triangular_factor(sys, sys.b);
  Eigen::MatrixXd C(n + 1, n + 1);
  for (Eigen::Index j = 0; j < n; ++j) C.col(j) = T.col(order[j]);
  C.col(n) = T.col(n);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(C);
  const Eigen::MatrixXd R = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(R.bottomRightCorner(n2 + 1, n2 + 1), Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(n2);
  if (!(std::abs(v(n2)) > 1e-12)) return false;
  const Eigen::VectorXd x2 = -v.head(n2) / v(n2);
  Eigen::VectorXd xp(n);
  xp.tail(n2) = x2;
  if (n1 > 0) {
    const Eigen::VectorXd rhs = R.block(0, n, n1, 1) - R.block(0, n1, n1, n2) * x2;
    xp.head(n1) = R.topLeftCorner(n1, n1).triangularView<Eigen::Upper>().solve(rhs);
  }
  x.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) x(order[j]) = xp(j);
  return true;
}

// bread = (Z^T A)^-1 (Z = A for LS); the rows of Z score the residuals.
// A sample's score is zero outside the columns of its rows' blocks, so the
// meat takes its outer product there only (the same sums as over all
// columns: the terms left out are zeros).
Eigen::MatrixXd covariance_of(const BlockSystem& sys, solve_detail::BlockPart Z,
                              const Eigen::MatrixXd& bread, const Eigen::VectorXd& e,
                              std::size_t samples, std::string& method) {
  const Eigen::Index n = sys.cols;
  const double m = static_cast<double>(sys.rows());
  if (samples >= 2 * static_cast<std::size_t>(n + 1)) {
    Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd score = Eigen::VectorXd::Zero(n);
    std::vector<unsigned char> in_score(static_cast<std::size_t>(n), 0);
    std::vector<Eigen::Index> cols;
    for (const auto& block : sys.blocks) {
      const Eigen::MatrixXd& Zb = block.*Z;
      for (Eigen::Index j : block.columns)
        if (!in_score[static_cast<std::size_t>(j)]) {
          in_score[static_cast<std::size_t>(j)] = 1;
          cols.push_back(j);
        }
      for (Eigen::Index r = 0; r < block.count(); ++r) {
        const Eigen::Index i = block.first + r;
        for (std::size_t q = 0; q < block.columns.size(); ++q)
          score(block.columns[q]) += Zb(r, static_cast<Eigen::Index>(q)) * e(i);
        if (i + 1 == sys.rows() || sys.row_sample[static_cast<std::size_t>(i) + 1] !=
                                       sys.row_sample[static_cast<std::size_t>(i)]) {
          std::sort(cols.begin(), cols.end());
          const Eigen::VectorXd s = score(cols);
          meat(cols, cols) += s * s.transpose();
          for (Eigen::Index j : cols) {
            score(j) = 0.0;
            in_score[static_cast<std::size_t>(j)] = 0;
          }
          cols.clear();
          if (r + 1 < block.count())
            for (Eigen::Index j : block.columns) {
              in_score[static_cast<std::size_t>(j)] = 1;
              cols.push_back(j);
            }
        }
      }
    }
    const double g = static_cast<double>(samples);
    const double cr1 = g / (g - 1.0) * (m - 1.0) / (m - static_cast<double>(n));
    method = "cluster-robust";
    return cr1 * bread * meat * bread.transpose();
  }
  method = "classical";
  return e.squaredNorm() / (m - static_cast<double>(n)) * bread *
         solve_detail::block_cross(sys, Z, Z) * bread.transpose();
}

// Column norms, used to scale A's columns to unit norm (zero columns kept).
Eigen::VectorXd column_scale(const BlockSystem& sys) {
  Eigen::VectorXd squares = Eigen::VectorXd::Zero(sys.cols);
  for (const auto& block : sys.blocks)
    squares(block.columns) += block.A.colwise().squaredNorm().transpose();
  Eigen::VectorXd scale = squares.cwiseSqrt();
  for (Eigen::Index j = 0; j < scale.size(); ++j)
    if (!(scale(j) > 0)) scale(j) = 1.0;
  return scale;
}

bool all_finite(const BlockSystem& sys) {
  if (!sys.b.allFinite()) return false;
  return std::all_of(sys.blocks.begin(), sys.blocks.end(),
                     [](const SystemBlock& block) { return block.A.allFinite(); });
}

// QR of D Z^T A D, D = diag(1 / scale): the column scaling keeps the IV normal
// matrix as well conditioned as the problem allows. x = D qr.solve(D Z^T b).
Eigen::ColPivHouseholderQR<Eigen::MatrixXd> scaled_iv_qr(const BlockSystem& sys,
                                                         const Eigen::VectorXd& scale) {
  const Eigen::MatrixXd Ds = scale.cwiseInverse().asDiagonal();
  return Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(
      Ds * solve_detail::block_cross(sys, &SystemBlock::Z, &SystemBlock::A) * Ds);
}

// Share of A^T A that the noise in A makes up, in the worst direction: the
// largest eigenvalue of (A^T A)^-1 S, where S estimates sum_i dA_i^T dA_i from
// the rows minus their instruments (A_i - (A_{i-1} + A_{i+1}) / 2 has 3/2 of a
// row's noise variance and, at these sampling rates, almost none of the
// motion). This is also the relative attenuation bias of LS in that direction.
// G = As^T As is taken from the triangular factor of As (the same matrix).
double regressor_noise_share(const BlockSystem& sys, const Eigen::MatrixXd& As_factor,
                             const Eigen::VectorXd& scale, Eigen::VectorXd* direction) {
  const Eigen::MatrixXd D = scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd S = D * solve_detail::block_gram_of_difference(sys) * D / 1.5;
  const Eigen::MatrixXd G = As_factor.transpose() * As_factor;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(S, G);
  if (ges.info() != Eigen::Success) return 0.0;
  const Eigen::Index last = ges.eigenvalues().size() - 1;
  if (direction) *direction = scale.cwiseInverse().asDiagonal() * ges.eigenvectors().col(last);
  return ges.eigenvalues()(last);
}

}  // namespace

Eigen::MatrixXd estimate_gain(const LinearSystem& sys, const SolveOptions& options,
                              const Eigen::MatrixXd& rhs) {
  return estimate_gain(block_system(sys), options, rhs);
}

Eigen::MatrixXd estimate_gain(const BlockSystem& sys, const SolveOptions& options,
                              const Eigen::MatrixXd& rhs) {
  const Eigen::VectorXd scale = column_scale(sys);
  const Eigen::MatrixXd Ds = scale.cwiseInverse().asDiagonal();
  if (options.estimator == Estimator::iv && sys.instruments)
    return Ds * scaled_iv_qr(sys, scale)
                    .solve(Ds * solve_detail::block_cross_dense(sys, &SystemBlock::Z, rhs));
  // LS: [A rhs] = Q T, so the least-squares solution of A D y = rhs is that
  // of T_A D y = Q_A^T rhs (T_A has A's column norms: the same pivots).
  const Eigen::Index n = sys.cols;
  const Eigen::MatrixXd T = solve_detail::triangular_factor(sys, rhs);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(T.topLeftCorner(n, n) * Ds);
  return Ds * qr.solve(T.topRightCorner(n, rhs.cols()));
}

Solution solve_system(const LinearSystem& sys, const SolveOptions& options) {
  if (sys.b.size() != sys.A.rows()) {
    Solution sol;
    sol.unknowns = sys.unknowns;
    sol.reason =
        "b has " + std::to_string(sys.b.size()) + " rows and A " + std::to_string(sys.A.rows());
    return sol;
  }
  return solve_system(block_system(sys), options);
}

Solution solve_system(const BlockSystem& sys, const SolveOptions& options) {
  Solution sol;
  sol.unknowns = sys.unknowns;
  sol.rows = static_cast<std::size_t>(sys.rows());
  sol.samples = std::set<int>(sys.row_sample.begin(), sys.row_sample.end()).size();
  const Eigen::Index m = sys.rows(), n = sys.cols;
  if (m <= n) {
    sol.reason = std::to_string(m) + " rows for " + std::to_string(n) + " unknowns";
    return sol;
  }
  if (!all_finite(sys)) {
    sol.reason = "the constraint rows contain NaN or Inf";
    return sol;
  }

  // [A b] = Q T (T square): A's singular values and right singular vectors
  // are T_A's, and Q_A^T b is T's last column, so no SVD needs the tall A.
  const Eigen::MatrixXd T = solve_detail::triangular_factor(sys, sys.b);
  const Eigen::MatrixXd TA = T.topLeftCorner(n, n);
  const Eigen::VectorXd Qtb = T.col(n).head(n);

  // Unscaled singular values decide the rank (see header).
  Eigen::JacobiSVD<Eigen::MatrixXd> raw(TA, Eigen::ComputeThinV);
  const Eigen::VectorXd& sr = raw.singularValues();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(sr(i) > options.rank_tolerance * sr(0)))
      sol.unidentifiable.push_back(describe_direction(raw.matrixV().col(i), sys.unknowns));

  const Eigen::VectorXd scale = column_scale(sys);
  const Eigen::MatrixXd As_factor = TA * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(As_factor, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  sol.condition_number = s(n - 1) > 0 ? s(0) / s(n - 1) : std::numeric_limits<double>::infinity();
  if (!sol.unidentifiable.empty()) {
    sol.reason = "rank deficient (unscaled singular value ratio " +
                 std::to_string(sr(n - 1) / sr(0)) + ", scaled condition number " +
                 std::to_string(sol.condition_number) + ")";
    return sol;
  }

  if (sys.instruments) {
    Eigen::VectorXd worst;
    sol.regressor_noise_share = regressor_noise_share(sys, As_factor, scale, &worst);
    if (sol.regressor_noise_share > options.max_regressor_noise_share) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "errors in variables: noise in the regressors makes up %.0f%% of the "
                    "information in the worst direction (limit %.0f%%; scaled condition "
                    "number %.3g)",
                    100 * sol.regressor_noise_share, 100 * options.max_regressor_noise_share,
                    sol.condition_number);
      sol.reason = buf;
      sol.unidentifiable.push_back(describe_direction(worst.normalized(), sys.unknowns));
      return sol;
    }
  }
  Eigen::VectorXd x =
      scale.cwiseInverse().asDiagonal() *
      (svd.matrixV() * (s.cwiseInverse().asDiagonal() * (svd.matrixU().transpose() * Qtb)));
  if (options.estimator == Estimator::tls) {
    Eigen::VectorXd xt;
    if (mixed_ls_tls(sys, xt) && xt.allFinite()) x = xt;
  }
  const bool iv = options.estimator == Estimator::iv && sys.instruments;
  Eigen::MatrixXd ZtA_inv;
  if (iv) {
    const Eigen::MatrixXd Ds = scale.cwiseInverse().asDiagonal();
    const auto qr = scaled_iv_qr(sys, scale);
    x = Ds * qr.solve(Ds * solve_detail::block_cross_dense(sys, &SystemBlock::Z, sys.b));
    ZtA_inv = Ds * qr.inverse() * Ds;
  }
  const Eigen::VectorXd e = sys.b - times(sys, x);
  sol.residual_std = std::sqrt(e.squaredNorm() / static_cast<double>(m - n));
  sol.r2 = centred_r2_of(sys.b, sys.row_kind, e);

  Eigen::MatrixXd cov;
  if (iv) {
    cov = covariance_of(sys, &SystemBlock::Z, ZtA_inv, e, sol.samples, sol.covariance_method);
  } else {
    // (A^T A)^-1 through the scaled SVD, better conditioned than forming A^T A.
    const Eigen::MatrixXd Vs = scale.cwiseInverse().asDiagonal() * svd.matrixV();
    const Eigen::MatrixXd AtA_inv =
        Vs * s.array().square().inverse().matrix().asDiagonal() * Vs.transpose();
    cov = covariance_of(sys, &SystemBlock::A, AtA_inv, e, sol.samples, sol.covariance_method);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::sqrt(std::max(0.0, eig.eigenvalues()(i))) > options.max_std)
      sol.unidentifiable.push_back(describe_direction(eig.eigenvectors().col(i), sys.unknowns));
  if (!sol.unidentifiable.empty()) {
    sol.reason = "standard deviation above max_std " + std::to_string(options.max_std) +
                 " m (scaled condition number " + std::to_string(sol.condition_number) + ")";
    return sol;
  }
  sol.identifiable = true;
  sol.x = x;
  sol.covariance = cov;
  return sol;
}

}  // namespace contactid
