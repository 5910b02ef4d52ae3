// A pose stream: T_WG(t) samples of the tool frame G in the world W.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "contactid/plugin_api.hpp"

namespace contactid {

struct PoseSample {
  double t = 0.0;                         ///< seconds, strictly increasing in a stream
  std::array<double, 3> p{};              ///< origin of G in W, metres
  std::array<double, 4> q{1.0, 0, 0, 0};  ///< unit quaternion, Hamilton, (w, x, y, z)
  std::size_t line = 0;                   ///< 1-based line in the source file (0: synthetic)
};

struct Trajectory {
  std::string source;  ///< file name for messages
  std::vector<PoseSample> samples;
  std::vector<std::string> labels;  ///< empty, or one per sample (the `label` column)

  bool has_labels() const { return !labels.empty(); }
  std::size_t size() const { return samples.size(); }
};

/// A pose with its rotation matrix, in the plain layout plugins read.
struct PoseMatrix {
  double t = 0.0;
  std::array<double, 9> rotation{};  ///< row-major
  std::array<double, 3> position{};
  /// Set by the outlier screening (segment/pose_outliers.hpp): the sample
  /// keeps its place in the stream, so segments and SEG.csv stay complete,
  /// but no contact gives rows for it, so it moves no estimate and no score.
  bool excluded = false;

  PoseView view() const { return PoseView{t, rotation.data(), position.data()}; }
  Eigen::Matrix3d R() const {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
  }
  Eigen::Vector3d p() const { return Eigen::Map<const Eigen::Vector3d>(position.data()); }
};

PoseMatrix to_matrix(const PoseSample& sample);
std::vector<PoseMatrix> to_matrices(const Trajectory& trajectory);

PoseSample make_sample(double t, const Eigen::Matrix3d& R, const Eigen::Vector3d& p);

}  // namespace contactid
