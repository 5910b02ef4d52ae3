// Synthetic rim points for the circle-fit tests: points on an arc, optionally with isotropic
// Gaussian noise from a fixed seed.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "contactid/fit/circle_fit.hpp"

namespace contactid::test {

/// m points evenly spread over an arc of `arc_deg` degrees starting at `start_deg`. A full
/// circle (360) does not repeat its first point.
inline std::vector<Eigen::Vector2d> arc_points(const Circle& c, double arc_deg, std::size_t m,
                                               double start_deg = 10.0) {
  const bool full = arc_deg >= 360.0;
  const double step = arc_deg / static_cast<double>(full ? m : m - 1);
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < m; ++i) {
    const double phi = (start_deg + step * static_cast<double>(i)) * std::numbers::pi / 180.0;
    pts.push_back(c.center + c.radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  }
  return pts;
}

inline std::vector<Eigen::Vector2d> add_noise(const std::vector<Eigen::Vector2d>& pts, double sigma,
                                              std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<Eigen::Vector2d> out = pts;
  for (auto& p : out) p += Eigen::Vector2d(n(rng), n(rng));
  return out;
}

inline Eigen::Vector3d params(const Circle& c) {
  return Eigen::Vector3d(c.center.x(), c.center.y(), c.radius);
}
inline Eigen::Vector3d params(const CircleFitResult& r) {
  return Eigen::Vector3d(r.center.x(), r.center.y(), r.radius);
}

}  // namespace contactid::test
