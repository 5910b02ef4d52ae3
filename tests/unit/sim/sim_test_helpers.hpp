// Geometry read back from sampled poses, independent of the simulator's own
// pose construction: only the DESIGN.md closure p + R (q_m + L e_z) is shared.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "contactid/pose.hpp"
#include "contactid/sim/simulate.hpp"

namespace contactid::sim::test {

struct SampleGeometry {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  Eigen::Vector3d axis;     ///< R e_z
  Eigen::Vector3d m_low;    ///< lowest rim direction in M
  Eigen::Vector3d lowest;   ///< lowest rim point in W
  Eigen::Vector3d leading;  ///< highest (leading) rim point in W
};

inline SampleGeometry geometry_of(const PoseSample& s, const SimConfig& c) {
  SampleGeometry g;
  const PoseMatrix m = to_matrix(s);
  g.R = m.R();
  g.p = m.p();
  g.axis = g.R.col(2);
  const double sxy = std::hypot(g.R(2, 0), g.R(2, 1));
  g.m_low = Eigen::Vector3d(-g.R(2, 0) / sxy, -g.R(2, 1) / sxy, 0.0);
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  g.lowest = g.p + g.R * (c.peg_length * ez + c.peg_radius * g.m_low);
  g.leading = g.p + g.R * (c.peg_length * ez - c.peg_radius * g.m_low);
  return g;
}

/// Insertion index of every sample (-1 in free phases), from the truth segments.
inline std::vector<int> insertion_per_sample(const SimResult& r) {
  std::vector<int> out(r.trajectory.size(), -2);
  for (const auto& seg : r.truth.segments) {
    for (std::size_t i = seg.first_index; i <= seg.last_index; ++i) out.at(i) = seg.insertion;
  }
  return out;
}

/// Rotation angle between two orientations.
inline double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

/// The sequence of labels with repeats collapsed.
inline std::vector<std::string> label_runs(const Trajectory& t) {
  std::vector<std::string> runs;
  for (const auto& l : t.labels) {
    if (runs.empty() || runs.back() != l) runs.push_back(l);
  }
  return runs;
}

}  // namespace contactid::sim::test
