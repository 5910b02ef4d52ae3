#include "contactid/window/small_svd.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace contactid::window {
namespace {

constexpr int kMax = static_cast<int>(kMaxUnknowns);
constexpr int kMaxSweeps = 60;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using SmallSquare =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;

// The order in which one sweep visits the k (k - 1) / 2 pairs, in rounds of
// pairs that share no row. Round robin (a tournament: one row stays, the
// others turn by one place per round) gives k / 2 independent pairs a round;
// up to 4 rows the plain cyclic order, one pair a round, converges in fewer
// sweeps and is as fast.
struct Schedule {
  std::array<std::array<int, 2>, kMax*(kMax - 1) / 2> pairs{};
  std::array<int, kMax*(kMax - 1) / 2 + 1> round_begin{};
  int rounds = 0;
};

Schedule make_schedule(int k) {
  Schedule s;
  int n = 0;
  auto close_round = [&] { s.round_begin[static_cast<std::size_t>(++s.rounds)] = n; };
  if (k <= 4) {
    for (int p = 0; p + 1 < k; ++p)
      for (int q = p + 1; q < k; ++q) {
        s.pairs[static_cast<std::size_t>(n++)] = {p, q};
        close_round();
      }
    return s;
  }
  const int m = k + (k & 1);  // an odd k plays a bye
  std::array<int, kMax + 1> ring{};
  for (int i = 0; i < m; ++i) ring[static_cast<std::size_t>(i)] = i;
  for (int round = 0; round + 1 < m; ++round) {
    for (int i = 0; i < m / 2; ++i) {
      const int a = ring[static_cast<std::size_t>(i)];
      const int b = ring[static_cast<std::size_t>(m - 1 - i)];
      if (a < k && b < k) s.pairs[static_cast<std::size_t>(n++)] = {std::min(a, b), std::max(a, b)};
    }
    close_round();
    std::rotate(ring.begin() + 1, ring.begin() + m - 1, ring.begin() + m);
  }
  return s;
}

const Schedule& schedule(int k) {
  static const std::array<Schedule, kMax + 1> all = [] {
    std::array<Schedule, kMax + 1> s;
    for (int k = 0; k <= kMax; ++k) s[static_cast<std::size_t>(k)] = make_schedule(k);
    return s;
  }();
  return all[static_cast<std::size_t>(k)];
}

SingularValueVector eigen_singular_values(const Eigen::Ref<const Eigen::MatrixXd>& square) {
  return Eigen::JacobiSVD<SmallSquare>(SmallSquare(square)).singularValues();
}

// Rows of `square` as the columns of `a` (column j at a[j * kMax]), scaled by
// a power of two so that the largest entry is in [1, 2): the squared norms can
// then neither overflow nor lose the small rows to underflow, and the scaling
// is exact. Returns the scale, 0 for a zero matrix, NaN for a non-finite one.
double load_rows(const Eigen::Ref<const Eigen::MatrixXd>& square, double* a) {
  const Eigen::Index k = square.rows();
  double largest = 0.0;
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) {
      const double v = std::abs(square(i, j));
      if (!(v <= std::numeric_limits<double>::max())) return kNaN;
      largest = std::max(largest, v);
    }
  if (largest == 0.0) return 0.0;
  const double scale = std::ldexp(1.0, -std::ilogb(largest));
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) a[i * kMax + j] = square(i, j) * scale;
  return scale;
}

// Orthogonalises the k columns of `a` pairwise; their squared norms in n2.
// Returns the sweeps taken, or -1 when kMaxSweeps did not suffice.
int orthogonalise(double* a, int k, double* n2) {
  const Schedule& s = schedule(k);
  // A pair counts as orthogonal when |a_p . a_q| <= k eps |a_p| |a_q|.
  const double tolerance = k * std::numeric_limits<double>::epsilon();
  std::array<double, kMax> norm{};
  for (int j = 0; j < k; ++j) {
    double sum = 0.0;
    for (int i = 0; i < k; ++i) sum += a[j * kMax + i] * a[j * kMax + i];
    n2[j] = sum;
    norm[static_cast<std::size_t>(j)] = std::sqrt(sum);
  }
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool rotated = false;
    for (int r = 0; r < s.rounds; ++r) {
      const int first = s.round_begin[static_cast<std::size_t>(r)];
      const int count = s.round_begin[static_cast<std::size_t>(r + 1)] - first;
      std::array<double, kMax / 2 + 1> cosine{}, sine{};
      std::array<bool, kMax / 2 + 1> rotate{};
      // Each round's pairs are independent: their dot products, then their
      // rotations, as separate loops the processor can overlap.
      for (int t = 0; t < count; ++t) {
        const auto [p, q] = s.pairs[static_cast<std::size_t>(first + t)];
        const double* ap = a + p * kMax;
        const double* aq = a + q * kMax;
        double g = 0.0;
        for (int i = 0; i < k; ++i) g += ap[i] * aq[i];
        const auto ut = static_cast<std::size_t>(t);
        rotate[ut] = std::abs(g) > tolerance * norm[static_cast<std::size_t>(p)] *
                                       norm[static_cast<std::size_t>(q)];
        if (!rotate[ut]) continue;
        // The rotation that zeroes the pair's inner product, the smaller angle.
        const double zeta = (n2[q] - n2[p]) / (2.0 * g);
        const double tangent =
            std::abs(zeta) > 1e8
                ? 0.5 / zeta
                : std::copysign(1.0, zeta) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        cosine[ut] = 1.0 / std::sqrt(1.0 + tangent * tangent);
        sine[ut] = cosine[ut] * tangent;
      }
      for (int t = 0; t < count; ++t) {
        const auto ut = static_cast<std::size_t>(t);
        if (!rotate[ut]) continue;
        rotated = true;
        const auto [p, q] = s.pairs[static_cast<std::size_t>(first + t)];
        double* ap = a + p * kMax;
        double* aq = a + q * kMax;
        const double c = cosine[ut], sn = sine[ut];
        double sp = 0.0, sq = 0.0;
        for (int i = 0; i < k; ++i) {
          const double x = ap[i], y = aq[i];
          ap[i] = c * x - sn * y;
          aq[i] = sn * x + c * y;
          sp += ap[i] * ap[i];
          sq += aq[i] * aq[i];
        }
        // Fresh sums, not the usual update n2 -/+ t g, which cancels for a
        // small row.
        n2[p] = sp;
        n2[q] = sq;
        norm[static_cast<std::size_t>(p)] = std::sqrt(sp);
        norm[static_cast<std::size_t>(q)] = std::sqrt(sq);
      }
    }
    if (!rotated) return sweep + 1;
  }
  return -1;
}

}  // namespace

SingularValueVector small_singular_values(const Eigen::Ref<const Eigen::MatrixXd>& square,
                                          int* sweeps) {
  if (square.rows() != square.cols() || square.rows() > kMaxUnknowns)
    throw std::invalid_argument("small_singular_values: a " + std::to_string(square.rows()) +
                                " x " + std::to_string(square.cols()) +
                                " matrix; square and at most " + std::to_string(kMaxUnknowns) +
                                " wide");
  const int k = static_cast<int>(square.rows());
  SingularValueVector values = SingularValueVector::Zero(k);
  int taken = 0;
  if (!sweeps) sweeps = &taken;
  *sweeps = 0;
  std::array<double, kMax * kMax> a{};
  const double scale = load_rows(square, a.data());
  if (std::isnan(scale)) return SingularValueVector::Constant(k, kNaN);
  if (scale == 0.0) return values;
  std::array<double, kMax> n2{};
  *sweeps = orthogonalise(a.data(), k, n2.data());
  if (*sweeps < 0) return eigen_singular_values(square);
  for (int j = 0; j < k; ++j) values(j) = std::sqrt(n2[static_cast<std::size_t>(j)]) / scale;
  std::sort(values.data(), values.data() + k, std::greater<>());
  return values;
}

double condition_number(const Eigen::Ref<const Eigen::MatrixXd>& square) {
  if (square.rows() != square.cols())
    throw std::invalid_argument("condition_number: the matrix is not square");
  const Eigen::Index k = square.rows();
  if (k == 0) return 1.0;
  if (!square.allFinite()) return kNaN;
  if (k > kMaxUnknowns) {
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(square).singularValues();
    return s(k - 1) > 0.0 ? s(0) / s(k - 1) : std::numeric_limits<double>::infinity();
  }
  const SingularValueVector s = small_singular_values(square);
  return s(k - 1) > 0.0 ? s(0) / s(k - 1) : std::numeric_limits<double>::infinity();
}

}  // namespace contactid::window
