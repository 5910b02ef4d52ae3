#include "contactid/segment/state_rows.hpp"

#include <Eigen/Geometry>

namespace contactid {
namespace {

// Small enough for first order at the noise levels of interest, large enough
// to stay far above rounding of values of order 1.
constexpr double kPositionStep = 1e-7;  // m
constexpr double kRotationStep = 1e-7;  // rad
// Second differences lose digits as 1/h^2: 1e-4 rad keeps rounding near 1e-8
// relative while the fourth-order term stays near 1e-9.
constexpr double kCurvatureStep = 1e-4;  // rad

LinearSystem rows_at(const StateModel& state, const PoseMatrix& pose) {
  const SegmentPoses one{std::span<const PoseMatrix>(&pose, 1), 0};
  return build_state_system(state, std::span<const SegmentPoses>(&one, 1));
}

PoseMatrix perturbed(const PoseMatrix& pose, int axis, bool rotate, double step) {
  PoseMatrix out = pose;
  if (!rotate) {
    out.position[static_cast<std::size_t>(axis)] += step;
    return out;
  }
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(step, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * pose.R();
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.rotation.data()) = R;
  return out;
}

// The pose moved by delta: position + delta[0..2], rotation exp(delta[3..5]) R
// (world frame), the parametrisation of pose_sensitive_rows.
PoseMatrix moved_along(const PoseMatrix& pose, const Eigen::Matrix<double, 6, 1>& delta) {
  PoseMatrix out = pose;
  for (std::size_t a = 0; a < 3; ++a) out.position[a] += delta(static_cast<Eigen::Index>(a));
  const Eigen::Vector3d w = delta.tail<3>();
  const double angle = w.norm();
  if (angle > 0.0) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * pose.R();
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.rotation.data()) = R;
  }
  return out;
}

}  // namespace

StateRows state_rows(const StateModel& state, std::span<const PoseMatrix> poses) {
  const SegmentPoses run{poses, 0};
  LinearSystem sys = build_state_system(state, std::span<const SegmentPoses>(&run, 1));
  StateRows out;
  out.unknowns = std::move(sys.unknowns);
  out.A = std::move(sys.A);
  out.b = std::move(sys.b);
  out.row_kind = std::move(sys.row_kind);
  out.offset.assign(poses.size() + 1, 0);
  // Rows of a sample are consecutive and in sample order (build_state_system).
  for (int s : sys.row_sample) ++out.offset[static_cast<std::size_t>(s) + 1];
  for (std::size_t i = 0; i < poses.size(); ++i) out.offset[i + 1] += out.offset[i];
  return out;
}

PoseSensitiveRows pose_sensitive_rows(const StateModel& state, const PoseMatrix& pose) {
  PoseSensitiveRows out;
  out.rows = rows_at(state, pose);
  if (out.rows.rows() == 0) return out;
  for (int k = 0; k < 6; ++k) {
    const bool rotate = k >= 3;
    const double step = rotate ? kRotationStep : kPositionStep;
    const LinearSystem moved = rows_at(state, perturbed(pose, k % 3, rotate, step));
    if (moved.rows() != out.rows.rows()) return out;
    out.dA[static_cast<std::size_t>(k)] = (moved.A - out.rows.A) / step;
    out.db[static_cast<std::size_t>(k)] = (moved.b - out.rows.b) / step;
  }
  out.valid = true;
  return out;
}

RowNoiseShift pose_noise_shift(const StateModel& state, const PoseMatrix& pose,
                               const Eigen::Matrix<double, 6, 6>& factor) {
  RowNoiseShift out;
  const LinearSystem base = rows_at(state, pose);
  if (base.rows() == 0) return out;
  out.A = Eigen::MatrixXd::Zero(base.rows(), base.cols());
  out.b = Eigen::VectorXd::Zero(base.rows());
  for (int j = 0; j < 6; ++j) {
    const double length = factor.col(j).norm();
    if (!(length > 0.0)) continue;
    // A unit step along the direction, scaled back by its length squared.
    const Eigen::Matrix<double, 6, 1> step = kCurvatureStep * factor.col(j) / length;
    const LinearSystem plus = rows_at(state, moved_along(pose, step));
    const LinearSystem minus = rows_at(state, moved_along(pose, -step));
    if (plus.rows() != base.rows() || minus.rows() != base.rows()) return out;
    const double weight = 0.5 * length * length / (kCurvatureStep * kCurvatureStep);
    out.A += weight * (plus.A - 2.0 * base.A + minus.A);
    out.b += weight * (plus.b - 2.0 * base.b + minus.b);
  }
  out.valid = true;
  return out;
}

Eigen::MatrixXd residual_covariance(const StateModel& state, const PoseMatrix& pose,
                                    const Eigen::VectorXd& y, const PoseNoise& noise,
                                    Eigen::Index rows) {
  const PoseSensitiveRows sens = pose_sensitive_rows(state, pose);
  if (!sens.valid || sens.rows.rows() != rows) return {};
  Eigen::MatrixXd J(rows, 6);
  for (std::size_t k = 0; k < 6; ++k)
    J.col(static_cast<Eigen::Index>(k)) = sens.db[k] - sens.dA[k] * y;
  Eigen::Matrix<double, 6, 1> variances;
  variances.head<3>().setConstant(noise.position_std * noise.position_std);
  variances.tail<3>().setConstant(noise.orientation_std * noise.orientation_std);
  return J * variances.asDiagonal() * J.transpose();
}

}  // namespace contactid
