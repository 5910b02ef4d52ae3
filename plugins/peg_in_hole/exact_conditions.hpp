// The exact contact conditions of the peg-in-hole contacts
// (ContactModel::exact_residual, DESIGN.md section 5). Unlike the rows of
// describe(), they hold for any motion: no contact point is a window
// constant, and no symmetry decides where on the rim the contact is. Each
// is one residual in metres:
//
//   c1, tip rim on the surface:   min over the tip rim of z          - h
//   c2, hole rim on the peg side: min over the hole rim of the
//                                 distance to the peg's axis         - r
//   c3, tip rim on the hole wall: max over the tip rim of the
//                                 horizontal distance to the hole axis - R_h
//   c4, tip rim on the hole rim:  max over the tip rim's two crossings of
//                                 z = h of their distance to the hole axis - R_h
//
// The c2 and c3 extrema are over a squared distance that is a trigonometric
// polynomial of degree 2 in the rim angle, solved to rounding (a grid, then
// Newton), so that the refinement's central differences see a smooth
// function: by the envelope theorem the angle's own error enters the value
// only to second order.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <span>

#include "contactid/plugin_sdk.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {

inline const char* const kHoleCenterX = "hole_center_x";
inline const char* const kHoleCenterY = "hole_center_y";
inline const char* const kHoleRadius = "hole_radius";

/// f(g) = c0 + c1 cos g + s1 sin g + c2 cos 2g + s2 sin 2g.
struct Trig2 {
  double c0 = 0, c1 = 0, s1 = 0, c2 = 0, s2 = 0;

  double value(double g) const {
    return c0 + c1 * std::cos(g) + s1 * std::sin(g) + c2 * std::cos(2 * g) + s2 * std::sin(2 * g);
  }
  double slope(double g) const {
    return -c1 * std::sin(g) + s1 * std::cos(g) - 2 * c2 * std::sin(2 * g) +
           2 * s2 * std::cos(2 * g);
  }
  double curvature(double g) const {
    return -c1 * std::cos(g) - s1 * std::sin(g) - 4 * c2 * std::cos(2 * g) -
           4 * s2 * std::sin(2 * g);
  }
};

/// Points of the coarse grid. f has at most two local minima, at least
/// ~pi/4 apart unless they are shallow, so 32 points bracket the global one.
inline constexpr int kTrigGridPoints = 32;

/// The global minimum of f over the circle (and where it is, in `argmin`).
inline double trig2_minimum(const Trig2& f, double* argmin = nullptr) {
  constexpr double kSpacing = 2.0 * std::numbers::pi / kTrigGridPoints;
  double best_g = 0.0, best = f.value(0.0);
  for (int i = 1; i < kTrigGridPoints; ++i) {
    const double g = i * kSpacing, v = f.value(g);
    if (v < best) best = v, best_g = g;
  }
  // Newton on the slope inside the grid cell pair around the best point; a
  // step that leaves it, or a concave spot, halves towards downhill instead.
  const double lo = best_g - kSpacing, hi = best_g + kSpacing;
  double g = best_g;
  for (int k = 0; k < 60; ++k) {
    const double s = f.slope(g), c = f.curvature(g);
    double next = c > 0 ? g - s / c : g - (s > 0 ? 0.25 : -0.25) * kSpacing;
    if (next < lo || next > hi) next = 0.5 * (g + (s > 0 ? lo : hi));
    const double step = next - g;
    g = next;
    if (std::abs(step) <= 1e-15 * (1.0 + std::abs(g))) break;
  }
  const double v = f.value(g);
  if (v < best) best = v, best_g = g;
  if (argmin) *argmin = best_g;
  return best;
}

/// c1: the tip rim's lowest point on the surface. parameters: r, L, h.
inline bool c1_exact(const PoseView& pose, std::span<const double> parameters,
                     std::span<double> residuals) {
  const double r = parameters[0], L = parameters[1], h = parameters[2];
  const double a31 = pose.rotation[6], a32 = pose.rotation[7], a33 = pose.rotation[8];
  residuals[0] = pose.position[2] + L * a33 - r * std::hypot(a31, a32) - h;
  return true;
}

/// c2: the hole rim's point nearest the peg's axis on the peg's side.
/// parameters: r, h, cx, cy, R_h.
inline bool c2_exact(const PoseView& pose, std::span<const double> parameters,
                     std::span<double> residuals) {
  const double r = parameters[0], h = parameters[1], R = parameters[4];
  const auto rot = sdk::rotation(pose);
  const Eigen::Vector3d d = rot.col(2);  // the peg's axis in W
  const Eigen::Vector3d c0(parameters[2] - pose.position[0], parameters[3] - pose.position[1],
                           h - pose.position[2]);
  // The rim point e(g) = c0 + R (cos g, sin g, 0) from the axis' point p:
  // distance^2 = |e|^2 - (e . d)^2.
  const double k = c0.dot(d);
  Trig2 f;
  f.c0 = c0.squaredNorm() + R * R - k * k - 0.5 * R * R * (d.x() * d.x() + d.y() * d.y());
  f.c1 = 2 * R * (c0.x() - k * d.x());
  f.s1 = 2 * R * (c0.y() - k * d.y());
  f.c2 = -0.5 * R * R * (d.x() * d.x() - d.y() * d.y());
  f.s2 = -R * R * d.x() * d.y();
  residuals[0] = std::sqrt(std::max(0.0, trig2_minimum(f))) - r;
  return true;
}

/// c3: the tip rim's point farthest from the hole's axis on the hole wall.
/// parameters: r, L, cx, cy, R_h.
inline bool c3_exact(const PoseView& pose, std::span<const double> parameters,
                     std::span<double> residuals) {
  const double r = parameters[0], L = parameters[1];
  const auto rot = sdk::rotation(pose);
  const Eigen::Vector3d tip = sdk::position(pose) + L * rot.col(2);
  const Eigen::Vector2d w(tip.x() - parameters[2], tip.y() - parameters[3]);
  const Eigen::Vector2d u = rot.col(0).head<2>(), v = rot.col(1).head<2>();
  // Horizontal offset of the rim point w + r (cos a u + sin a v); its
  // square's maximum is the minimum of the negated polynomial.
  Trig2 f;
  f.c0 = -(w.squaredNorm() + 0.5 * r * r * (u.squaredNorm() + v.squaredNorm()));
  f.c1 = -2 * r * w.dot(u);
  f.s1 = -2 * r * w.dot(v);
  f.c2 = -0.5 * r * r * (u.squaredNorm() - v.squaredNorm());
  f.s2 = -r * r * u.dot(v);
  residuals[0] = std::sqrt(std::max(0.0, -trig2_minimum(f))) - parameters[4];
  return true;
}

/// c4: the tip rim's crossings of the surface plane, the farther one on the
/// hole rim. parameters: r, L, h, cx, cy, R_h. False where the tip rim does
/// not cross z = h (or lies in it).
inline bool c4_exact(const PoseView& pose, std::span<const double> parameters,
                     std::span<double> residuals) {
  const double r = parameters[0], L = parameters[1], h = parameters[2];
  const auto rot = sdk::rotation(pose);
  const Eigen::Vector3d tip = sdk::position(pose) + L * rot.col(2);
  const Eigen::Vector3d u = rot.col(0), v = rot.col(1);
  // z(a) = tip_z + r (cos a u_z + sin a v_z) = tip_z + S cos(a - phi).
  const double S = r * std::hypot(u.z(), v.z());
  if (!(S > 0.0)) return false;
  const double c = (h - tip.z()) / S;
  if (!(std::abs(c) < 1.0)) return false;
  const double phi = std::atan2(v.z(), u.z()), half = std::acos(c);
  const Eigen::Vector2d centre(parameters[3], parameters[4]);
  double farthest = 0.0;
  for (const double a : {phi + half, phi - half}) {
    const Eigen::Vector3d point = tip + r * (std::cos(a) * u + std::sin(a) * v);
    farthest = std::max(farthest, (point.head<2>() - centre).norm());
  }
  residuals[0] = farthest - parameters[5];
  return true;
}

/// The parameters each condition reads, in its argument order: what a
/// contact declares with .exact_condition(kC2ExactParameters, 1).
inline const char* const kC1ExactParameters[] = {kPegRadius, kPegLength, kSurfaceHeight};
inline const char* const kC2ExactParameters[] = {kPegRadius, kSurfaceHeight, kHoleCenterX,
                                                 kHoleCenterY, kHoleRadius};
inline const char* const kC3ExactParameters[] = {kPegRadius, kPegLength, kHoleCenterX, kHoleCenterY,
                                                 kHoleRadius};
inline const char* const kC4ExactParameters[] = {kPegRadius,   kPegLength,   kSurfaceHeight,
                                                 kHoleCenterX, kHoleCenterY, kHoleRadius};

/// What every peg contact shares: its descriptor from Model::static_descriptor()
/// (which the export macro reads too) and its exact condition, so that a
/// contact's file holds its descriptor and its rows.
template <class Model,
          bool (*condition)(const PoseView&, std::span<const double>, std::span<double>)>
class PegContact : public ContactModel {
 public:
  const PluginDescriptor& descriptor() const final { return Model::static_descriptor(); }
  bool exact_residual(const PoseView& pose, std::span<const double> parameters,
                      std::span<double> residuals) const final {
    return condition(pose, parameters, residuals);
  }
};

}  // namespace contactid::peg
