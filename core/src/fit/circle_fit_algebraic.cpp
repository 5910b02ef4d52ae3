// Algebraic circle fits (Kasa; Pratt, Taubin and Hyper as in Al-Sharadqah & Chernov 2009,
// following Chernov's SVD formulations, which never form the moment matrix and so keep the
// full precision of the data).
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <string>

#include "circle_fit_internal.hpp"
#include "contactid/errors.hpp"
#include "contactid/fit/circle_fit.hpp"

namespace contactid {

namespace fit_detail {

namespace {

using RowsZ = Eigen::Matrix<double, Eigen::Dynamic, 4>;

// Below this relative singular value the data lie on a circle to rounding, and the null
// vector of Z is the exact answer for every normalisation.
constexpr double kExactFitRatio = 1e-12;

RowsZ design_matrix(const NormalizedPoints& p) {
  RowsZ z(p.u.rows(), 4);
  z.col(0) = p.u.rowwise().squaredNorm();
  z.col(1) = p.u.col(0);
  z.col(2) = p.u.col(1);
  z.col(3).setOnes();
  return z;
}

// Coefficients (A, B, C, D) of A z + B x + C y + D = 0 to a circle.
Circle to_circle(const Eigen::Vector4d& a, const std::string& who) {
  const double disc = a(1) * a(1) + a(2) * a(2) - 4.0 * a(0) * a(3);
  Circle c;
  c.center = -a.segment<2>(1) / (2.0 * a(0));
  c.radius = std::sqrt(disc) / (2.0 * std::abs(a(0)));
  if (!(disc > 0.0) || !c.center.allFinite() || !std::isfinite(c.radius)) {
    throw NotIdentifiable(
        who + ": the algebraic solution is no finite circle (A = " + format_number(a(0)) +
        ", B^2 + C^2 - 4AD = " + format_number(disc) + "): the points are collinear");
  }
  return c;
}

// Minimises |Z a|^2 subject to a^T N a = 1 given N^-1 (N has exactly one negative eigenvalue,
// so M a = eta N a has one negative eta; the answer is the smallest positive one). With
// Z = U S V^T and b = S V^T a the problem becomes the symmetric eigenproblem
// (S V^T N^-1 V S) b = eta b.
Eigen::Vector4d constrained_min(const RowsZ& z, const Eigen::Matrix4d& n_inv,
                                const std::string& who) {
  const Eigen::JacobiSVD<RowsZ> svd(z, Eigen::ComputeFullV);
  const Eigen::Matrix4d& v = svd.matrixV();
  // Three points: Z is 3 x 4 and its null vector is the circle through them.
  if (z.rows() < 4) return v.col(3);
  const Eigen::Vector4d s = svd.singularValues();
  if (s(3) < kExactFitRatio * s(0)) return v.col(3);

  const Eigen::Matrix4d w = v * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(w.transpose() * n_inv * w);
  int best = -1;
  for (int k = 0; k < 4; ++k) {
    if (eig.eigenvalues()(k) > 0.0) {
      best = k;
      break;  // ascending order: the first positive is the smallest
    }
  }
  if (best < 0) {
    throw NotIdentifiable(who + ": the generalised eigenproblem has no positive eigenvalue");
  }
  return v * s.cwiseInverse().asDiagonal() * eig.eigenvectors().col(best);
}

}  // namespace

Circle kasa_normalized(const NormalizedPoints& p) {
  // z + B x + C y + D = 0 in the least-squares sense.
  Eigen::Matrix<double, Eigen::Dynamic, 3> a(p.u.rows(), 3);
  a.leftCols<2>() = p.u;
  a.col(2).setOnes();
  const Eigen::VectorXd rhs = -p.u.rowwise().squaredNorm();
  const Eigen::Vector3d bcd = a.colPivHouseholderQr().solve(rhs);
  return to_circle(Eigen::Vector4d(1.0, bcd(0), bcd(1), bcd(2)), "Kasa circle fit");
}

Circle pratt_normalized(const NormalizedPoints& p) {
  // P = [0 0 0 -2; 0 1 0 0; 0 0 1 0; -2 0 0 0] (B^2 + C^2 - 4AD = 1).
  Eigen::Matrix4d n_inv = Eigen::Matrix4d::Zero();
  n_inv(1, 1) = n_inv(2, 2) = 1.0;
  n_inv(0, 3) = n_inv(3, 0) = -0.5;
  const std::string who = "Pratt circle fit";
  return to_circle(constrained_min(design_matrix(p), n_inv, who), who);
}

Circle taubin_normalized(const NormalizedPoints& p) {
  // With centred data the Taubin normalisation is 4 mean(z) A^2 + B^2 + C^2 = 1, and the
  // optimal D = -mean(z) A; substituting A' = 2 sqrt(mean z) A leaves a plain smallest
  // singular vector of [(z - mean z) / (2 sqrt(mean z)), x, y].
  const Eigen::VectorXd zc = p.u.rowwise().squaredNorm();
  const double zbar = zc.mean();
  const double root = 2.0 * std::sqrt(zbar);
  Eigen::Matrix<double, Eigen::Dynamic, 3> m(p.u.rows(), 3);
  m.col(0) = (zc.array() - zbar).matrix() / root;
  m.rightCols<2>() = p.u;
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(m, Eigen::ComputeFullV);
  const Eigen::Vector3d v = svd.matrixV().col(2);
  const double a = v(0) / root;
  return to_circle(Eigen::Vector4d(a, v(1), v(2), -zbar * a), "Taubin circle fit");
}

Circle hyper_normalized(const NormalizedPoints& p) {
  // H = 2T - P; centred, H = [8 zbar 0 0 2; 0 1 0 0; 0 0 1 0; 2 0 0 0], whose inverse is below.
  const double zbar = p.u.rowwise().squaredNorm().mean();
  Eigen::Matrix4d n_inv = Eigen::Matrix4d::Zero();
  n_inv(1, 1) = n_inv(2, 2) = 1.0;
  n_inv(0, 3) = n_inv(3, 0) = 0.5;
  n_inv(3, 3) = -2.0 * zbar;
  const std::string who = "Hyper circle fit";
  return to_circle(constrained_min(design_matrix(p), n_inv, who), who);
}

}  // namespace fit_detail

namespace {

constexpr double kAlgebraicConditionLimit = CircleFitOptions{}.max_condition_number;

Circle run_algebraic(std::span<const Eigen::Vector2d> points, const std::string& who,
                     Circle (*fit)(const fit_detail::NormalizedPoints&)) {
  const fit_detail::NormalizedPoints p = fit_detail::normalize_points(points, who);
  const Circle c = fit(p);
  fit_detail::require_condition(fit_detail::direction_condition_number(p.u, c),
                                kAlgebraicConditionLimit, who);
  return p.to_original(c);
}

}  // namespace

Circle fit_circle_kasa(std::span<const Eigen::Vector2d> points) {
  return run_algebraic(points, "Kasa circle fit", fit_detail::kasa_normalized);
}
Circle fit_circle_pratt(std::span<const Eigen::Vector2d> points) {
  return run_algebraic(points, "Pratt circle fit", fit_detail::pratt_normalized);
}
Circle fit_circle_taubin(std::span<const Eigen::Vector2d> points) {
  return run_algebraic(points, "Taubin circle fit", fit_detail::taubin_normalized);
}
Circle fit_circle_hyper(std::span<const Eigen::Vector2d> points) {
  return run_algebraic(points, "Hyper circle fit", fit_detail::hyper_normalized);
}

}  // namespace contactid
