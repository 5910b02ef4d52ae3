// Exact synthetic poses for one contact, built independently of the core's
// row builder: the contact point is placed from the plugin's own affine
// description and the tool position follows from the closure p = q_w - R q_g.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

#include "contactid/closure/bound_contact.hpp"

namespace contactid::test {

using RotationOfTime = std::function<Eigen::Matrix3d(double)>;

/// values: the model's parameters, then a value for every coordinate
/// (constant coordinates keep it; free ones get value + 0.01 sin(1.7 t + j)).
inline std::vector<PoseMatrix> exact_poses(const BoundContact& c, const std::vector<double>& values,
                                           const RotationOfTime& rotation, int samples) {
  const auto& d = c.descriptor();
  const int P = static_cast<int>(d.parameter_count), K = static_cast<int>(d.coordinate_count);
  std::vector<PoseMatrix> out;
  for (int i = 0; i < samples; ++i) {
    const double t = 0.02 * i;
    PoseMatrix pose = to_matrix(make_sample(t, rotation(t), Eigen::Vector3d::Zero()));
    std::vector<double> buf(6 + 6 * P + 3 * K, 0.0);
    ContactPointAffine a{buf.data(), buf.data() + 3, buf.data() + 3 + 3 * P, buf.data() + 6 + 3 * P,
                         buf.data() + 6 + 6 * P};
    if (!c.model->describe(pose.view(), a)) continue;
    Eigen::Vector3d qg = Eigen::Map<Eigen::Vector3d>(a.object_offset);
    Eigen::Vector3d qw = Eigen::Map<Eigen::Vector3d>(a.env_offset);
    for (int j = 0; j < P; ++j) {
      qg += values[j] * Eigen::Map<Eigen::Vector3d>(a.object_parameters + 3 * j);
      qw += values[j] * Eigen::Map<Eigen::Vector3d>(a.env_parameters + 3 * j);
    }
    for (int j = 0; j < K; ++j) {
      const bool is_free = std::find(c.free_coordinates.begin(), c.free_coordinates.end(), j) !=
                           c.free_coordinates.end();
      const double z = values[P + j] + (is_free ? 0.01 * std::sin(1.7 * t + j) : 0.0);
      const Eigen::Vector3d g = Eigen::Map<Eigen::Vector3d>(a.coordinate_columns + 3 * j);
      (d.coordinates[j].side == Side::object ? qg : qw) += z * g;
    }
    const Eigen::Matrix3d R = pose.R();
    out.push_back(to_matrix(make_sample(t, R, qw - R * qg)));
  }
  return out;
}

/// Rocking about two horizontal axes plus heading changes, peg tip down.
inline Eigen::Matrix3d general_rotation(double t) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(0.3 * std::sin(0.9 * t), Vector3d::UnitZ()) *
          AngleAxisd(M_PI, Vector3d::UnitX()) *
          AngleAxisd(0.25 + 0.12 * std::sin(2.1 * t), Vector3d::UnitX()) *
          AngleAxisd(0.1 + 0.15 * std::cos(1.3 * t), Vector3d::UnitY()))
      .toRotationMatrix();
}

/// Rocking about one fixed horizontal axis only.
inline Eigen::Matrix3d single_axis_rotation(double t) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(M_PI, Vector3d::UnitX()) *
          AngleAxisd(0.25 + 0.12 * std::sin(2.1 * t), Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace contactid::test
