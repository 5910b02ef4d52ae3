#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "circle_fit_internal.hpp"
#include "contactid/errors.hpp"

namespace contactid::fit_detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Across-line spread below this fraction of the along-line spread is rounding, not curvature:
// a circle through such points would span less than ~1e-8 rad, with a condition number ~1e16.
constexpr double kCollinearAspect = 1e-8;

}  // namespace

std::string format_number(double value) {
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

NormalizedPoints normalize_points(std::span<const Eigen::Vector2d> points, const std::string& who) {
  const std::size_t m = points.size();
  if (m < 3) {
    throw NotIdentifiable(who + ": a circle needs at least 3 points, got " + std::to_string(m));
  }
  double max_abs = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < m; ++i) {
    if (!points[i].allFinite()) {
      throw NotIdentifiable(who + ": point " + std::to_string(i) + " is not finite (" +
                            format_number(points[i].x()) + ", " + format_number(points[i].y()) +
                            ")");
    }
    max_abs = std::max(max_abs, points[i].cwiseAbs().maxCoeff());
    sum += points[i];
  }

  NormalizedPoints out;
  out.centroid = sum / static_cast<double>(m);
  out.u.resize(static_cast<Eigen::Index>(m), 2);
  for (std::size_t i = 0; i < m; ++i) {
    out.u.row(static_cast<Eigen::Index>(i)) = (points[i] - out.centroid).transpose();
  }
  const double spread = std::sqrt(out.u.squaredNorm() / static_cast<double>(m));
  // The spread is only meaningful above the rounding of the coordinates themselves.
  if (!(spread > 64.0 * kEps * max_abs)) {
    throw NotIdentifiable(who + ": all " + std::to_string(m) + " points coincide (rms spread " +
                          format_number(spread) + " about (" + format_number(out.centroid.x()) +
                          ", " + format_number(out.centroid.y()) + "))");
  }
  out.scale = spread;
  out.u /= spread;

  // Scatter of the centred points: its eigenvalues are the squared spreads along and across
  // the best-fitting line.
  const Eigen::Matrix2d scatter = out.u.transpose() * out.u / static_cast<double>(m);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const double across = std::sqrt(std::max(eig.eigenvalues()(0), 0.0));
  const double along = std::sqrt(eig.eigenvalues()(1));
  if (across < kCollinearAspect * along) {
    throw NotIdentifiable(
        who + ": the points are collinear (spread across their line is " +
        format_number(across / along) +
        " of the spread along it; condition number of the scatter " +
        format_number(across > 0.0 ? along / across : std::numeric_limits<double>::infinity()) +
        ")");
  }
  return out;
}

double direction_condition_number(const Eigen::Matrix<double, Eigen::Dynamic, 2>& u,
                                  const Circle& circle) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> w(u.rows(), 3);
  for (Eigen::Index i = 0; i < u.rows(); ++i) {
    const Eigen::Vector2d d = u.row(i).transpose() - circle.center;
    const double rho = d.norm();
    // A point at the centre has no direction; it contributes only to the radius column.
    const Eigen::Vector2d dir = rho > 0.0 ? Eigen::Vector2d(d / rho) : Eigen::Vector2d::Zero();
    w.row(i) << dir.x(), dir.y(), 1.0;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(w);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(2) > 0.0)) return std::numeric_limits<double>::infinity();
  return s(0) / s(2);
}

void require_condition(double cond, double limit, const std::string& who) {
  if (!(cond <= limit)) {
    throw NotIdentifiable(who + ": condition number " + format_number(cond) +
                          " exceeds the limit " + format_number(limit) +
                          " (the points cover too short an arc: nearly collinear)");
  }
}

}  // namespace contactid::fit_detail
