#include "contactid/solve/solve.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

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

double centred_r2(const LinearSystem& sys, const Eigen::VectorXd& x) {
  std::map<int, std::pair<double, int>> sums;  // kind -> (sum, count)
  for (Eigen::Index i = 0; i < sys.rows(); ++i) {
    auto& s = sums[sys.row_kind[i]];
    s.first += sys.b(i);
    s.second += 1;
  }
  double sst = 0, ssr = 0;
  const Eigen::VectorXd e = sys.b - sys.A * x;
  for (Eigen::Index i = 0; i < sys.rows(); ++i) {
    const auto& s = sums[sys.row_kind[i]];
    const double d = sys.b(i) - s.first / s.second;
    sst += d * d;
    ssr += e(i) * e(i);
  }
  if (!(sst > 0)) return ssr == 0 ? 1.0 : -std::numeric_limits<double>::infinity();
  return 1.0 - ssr / sst;
}

std::vector<bool> exact_columns(const LinearSystem& sys) {
  std::vector<bool> exact(static_cast<std::size_t>(sys.cols()), true);
  for (Eigen::Index j = 0; j < sys.cols(); ++j) {
    const double scale = std::max(1.0, sys.A.col(j).cwiseAbs().maxCoeff());
    std::map<int, double> first;
    for (Eigen::Index i = 0; i < sys.rows() && exact[j]; ++i) {
      auto [it, inserted] = first.emplace(sys.row_kind[i], sys.A(i, j));
      if (!inserted && std::abs(it->second - sys.A(i, j)) > 1e-12 * scale) exact[j] = false;
    }
  }
  return exact;
}

namespace {

// Mixed LS-TLS on the unscaled system; falls back to LS (returns false) when
// the TLS problem is nongeneric.
bool mixed_ls_tls(const LinearSystem& sys, Eigen::VectorXd& x) {
  const auto exact = exact_columns(sys);
  std::vector<Eigen::Index> order;
  for (Eigen::Index j = 0; j < sys.cols(); ++j)
    if (exact[j]) order.push_back(j);
  const auto n1 = static_cast<Eigen::Index>(order.size());
  for (Eigen::Index j = 0; j < sys.cols(); ++j)
    if (!exact[j]) order.push_back(j);
  const Eigen::Index n = sys.cols(), n2 = n - n1;
  if (n2 == 0) return false;

  Eigen::MatrixXd C(sys.rows(), n + 1);
  for (Eigen::Index j = 0; j < n; ++j) C.col(j) = sys.A.col(order[j]);
  C.col(n) = sys.b;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(C);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(n + 1).triangularView<Eigen::Upper>();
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
Eigen::MatrixXd covariance_of(const LinearSystem& sys, const Eigen::MatrixXd& Z,
                              const Eigen::MatrixXd& bread, const Eigen::VectorXd& e,
                              std::size_t samples, std::string& method) {
  const Eigen::Index n = sys.cols();
  const double m = static_cast<double>(sys.rows());
  if (samples >= 2 * static_cast<std::size_t>(n + 1)) {
    Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd score = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < sys.rows(); ++i) {
      score += Z.row(i).transpose() * e(i);
      if (i + 1 == sys.rows() || sys.row_sample[i + 1] != sys.row_sample[i]) {
        meat.noalias() += score * score.transpose();
        score.setZero();
      }
    }
    const double g = static_cast<double>(samples);
    const double cr1 = g / (g - 1.0) * (m - 1.0) / (m - static_cast<double>(n));
    method = "cluster-robust";
    return cr1 * bread * meat * bread.transpose();
  }
  method = "classical";
  return e.squaredNorm() / (m - static_cast<double>(n)) * bread * (Z.transpose() * Z) *
         bread.transpose();
}

}  // namespace

namespace {

// Column norms, used to scale A's columns to unit norm (zero columns kept).
Eigen::VectorXd column_scale(const Eigen::MatrixXd& A) {
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < scale.size(); ++j)
    if (!(scale(j) > 0)) scale(j) = 1.0;
  return scale;
}

// QR of D Z^T A D, D = diag(1 / scale): the column scaling keeps the IV normal
// matrix as well conditioned as the problem allows. x = D qr.solve(D Z^T b).
Eigen::ColPivHouseholderQR<Eigen::MatrixXd> scaled_iv_qr(const LinearSystem& sys,
                                                         const Eigen::VectorXd& scale) {
  const Eigen::MatrixXd Ds = scale.cwiseInverse().asDiagonal();
  return Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(Ds * (sys.Z.transpose() * sys.A) * Ds);
}

// Share of A^T A that the noise in A makes up, in the worst direction: the
// largest eigenvalue of (A^T A)^-1 S, where S estimates sum_i dA_i^T dA_i from
// the rows minus their instruments (A_i - (A_{i-1} + A_{i+1}) / 2 has 3/2 of a
// row's noise variance and, at these sampling rates, almost none of the
// motion). This is also the relative attenuation bias of LS in that direction.
double regressor_noise_share(const LinearSystem& sys, const Eigen::MatrixXd& As,
                             const Eigen::VectorXd& scale, Eigen::VectorXd* direction) {
  const Eigen::MatrixXd Ds = (sys.A - sys.Z) * scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd S = Ds.transpose() * Ds / 1.5;
  const Eigen::MatrixXd G = As.transpose() * As;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(S, G);
  if (ges.info() != Eigen::Success) return 0.0;
  const Eigen::Index last = ges.eigenvalues().size() - 1;
  if (direction) *direction = scale.cwiseInverse().asDiagonal() * ges.eigenvectors().col(last);
  return ges.eigenvalues()(last);
}

}  // namespace

Eigen::MatrixXd estimate_gain(const LinearSystem& sys, const SolveOptions& options,
                              const Eigen::MatrixXd& rhs) {
  const Eigen::VectorXd scale = column_scale(sys.A);
  const Eigen::MatrixXd Ds = scale.cwiseInverse().asDiagonal();
  if (options.estimator == Estimator::iv && sys.Z.rows() == sys.A.rows())
    return Ds * scaled_iv_qr(sys, scale).solve(Ds * (sys.Z.transpose() * rhs));
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(sys.A * Ds);
  return Ds * qr.solve(rhs);
}

Solution solve_system(const LinearSystem& sys, const SolveOptions& options) {
  Solution sol;
  sol.unknowns = sys.unknowns;
  sol.rows = static_cast<std::size_t>(sys.rows());
  sol.samples = std::set<int>(sys.row_sample.begin(), sys.row_sample.end()).size();
  const Eigen::Index m = sys.rows(), n = sys.cols();
  if (m <= n) {
    sol.reason = std::to_string(m) + " rows for " + std::to_string(n) + " unknowns";
    return sol;
  }
  if (!sys.A.allFinite() || !sys.b.allFinite()) {
    sol.reason = "the constraint rows contain NaN or Inf";
    return sol;
  }

  // Unscaled singular values decide the rank (see header).
  Eigen::JacobiSVD<Eigen::MatrixXd> raw(sys.A, Eigen::ComputeThinV);
  const Eigen::VectorXd& sr = raw.singularValues();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(sr(i) > options.rank_tolerance * sr(0)))
      sol.unidentifiable.push_back(describe_direction(raw.matrixV().col(i), sys.unknowns));

  const Eigen::VectorXd scale = column_scale(sys.A);
  const Eigen::MatrixXd As = sys.A * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  sol.condition_number = s(n - 1) > 0 ? s(0) / s(n - 1) : std::numeric_limits<double>::infinity();
  if (!sol.unidentifiable.empty()) {
    sol.reason = "rank deficient (unscaled singular value ratio " +
                 std::to_string(sr(n - 1) / sr(0)) + ", scaled condition number " +
                 std::to_string(sol.condition_number) + ")";
    return sol;
  }

  if (sys.Z.rows() == m && sys.Z.cols() == n) {
    Eigen::VectorXd worst;
    sol.regressor_noise_share = regressor_noise_share(sys, As, scale, &worst);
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
      (svd.matrixV() * (s.cwiseInverse().asDiagonal() * (svd.matrixU().transpose() * sys.b)));
  if (options.estimator == Estimator::tls) {
    Eigen::VectorXd xt;
    if (mixed_ls_tls(sys, xt) && xt.allFinite()) x = xt;
  }
  const bool iv = options.estimator == Estimator::iv && sys.Z.rows() == m && sys.Z.cols() == n;
  Eigen::MatrixXd ZtA_inv;
  if (iv) {
    const Eigen::MatrixXd Ds = scale.cwiseInverse().asDiagonal();
    const auto qr = scaled_iv_qr(sys, scale);
    x = Ds * qr.solve(Ds * (sys.Z.transpose() * sys.b));
    ZtA_inv = Ds * qr.inverse() * Ds;
  }
  const Eigen::VectorXd e = sys.b - sys.A * x;
  sol.residual_std = std::sqrt(e.squaredNorm() / static_cast<double>(m - n));
  sol.r2 = centred_r2(sys, x);

  Eigen::MatrixXd cov;
  if (iv) {
    cov = covariance_of(sys, sys.Z, ZtA_inv, e, sol.samples, sol.covariance_method);
  } else {
    // (A^T A)^-1 through the scaled SVD, better conditioned than forming A^T A.
    const Eigen::MatrixXd Vs = scale.cwiseInverse().asDiagonal() * svd.matrixV();
    const Eigen::MatrixXd AtA_inv =
        Vs * s.array().square().inverse().matrix().asDiagonal() * Vs.transpose();
    cov = covariance_of(sys, sys.A, AtA_inv, e, sol.samples, sol.covariance_method);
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
