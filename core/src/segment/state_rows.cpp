#include "contactid/segment/state_rows.hpp"

#include <Eigen/Geometry>
#include <algorithm>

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

// The state's rows at one pose from its contacts' rows there, laid out as
// build_state_system lays out one sample (contacts in order, each contact's
// rows in order, parameters added onto zero, constants assigned), so that the
// values are the same to the bit. `moved` < 0: the rows at the pose itself.
void stack_contact_rows(const StateColumns& columns,
                        std::span<const ContactSensitivity* const> contacts, int moved,
                        Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  Eigen::Index m = 0;
  auto rows_of = [&](std::size_t c) -> const ContactRows& {
    return moved < 0 ? contacts[c]->at : contacts[c]->moved[static_cast<std::size_t>(moved)];
  };
  for (std::size_t c = 0; c < contacts.size(); ++c) m += rows_of(c).count;
  A.setZero(m, static_cast<Eigen::Index>(columns.unknowns.size()));
  b.resize(m);
  Eigen::Index row = 0;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const ContactRows& own = rows_of(c);
    const std::vector<Eigen::Index>& cols = columns.contact_columns[c];
    const std::size_t P = columns.parameter_count[c];
    for (int r = 0; r < own.count; ++r, ++row) {
      for (std::size_t j = 0; j < P; ++j) A(row, cols[j]) += own.a(r, static_cast<Eigen::Index>(j));
      for (std::size_t j = P; j < cols.size(); ++j)
        A(row, cols[j]) = own.a(r, static_cast<Eigen::Index>(j));
      b(row) = own.b(r);
    }
  }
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
  const StateColumns columns = state_columns(state);
  std::vector<ContactSensitivity> sensitivities(state.contacts.size());
  std::vector<const ContactSensitivity*> contacts(state.contacts.size());
  for (std::size_t c = 0; c < state.contacts.size(); ++c) {
    contact_sensitivity(state.contacts[c], pose, sensitivities[c]);
    contacts[c] = &sensitivities[c];
  }
  PoseSensitiveRows out;
  assemble_pose_sensitive_rows(columns, contacts, out);
  // The rest of build_state_system's system for one sample: one pose has no
  // neighbours, so each row's instrument is the row itself.
  out.rows.unknowns = columns.unknowns;
  out.rows.Z = out.rows.A;
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    for (int r = 0; r < sensitivities[c].at.count; ++r) {
      out.rows.row_kind.push_back(static_cast<int>(c * 3) + r);
      out.rows.row_sample.push_back(0);
    }
  return out;
}

void contact_sensitivity(const BoundContact& contact, const PoseMatrix& pose,
                         ContactSensitivity& out) {
  contact_rows(contact, pose, out.at);
  for (int k = 0; k < 6; ++k) {
    const bool rotate = k >= 3;
    const double step = rotate ? kRotationStep : kPositionStep;
    contact_rows(contact, perturbed(pose, k % 3, rotate, step),
                 out.moved[static_cast<std::size_t>(k)]);
  }
}

StateColumns state_columns(const StateModel& state) {
  const StateLayout layout = state_layout(state, 1);
  StateColumns out;
  out.unknowns = layout.names();
  std::size_t offset = 0;  // of the contact's first constant among the locals
  for (const auto& contact : state.contacts) {
    std::vector<Eigen::Index> cols;
    for (const auto& p : contact.parameters)
      cols.push_back(static_cast<Eigen::Index>(
          std::find(layout.globals.begin(), layout.globals.end(), p) - layout.globals.begin()));
    for (std::size_t j = 0; j < contact.constant_coordinates.size(); ++j)
      cols.push_back(static_cast<Eigen::Index>(layout.local_column(0, offset + j)));
    offset += contact.constant_coordinates.size();
    out.contact_columns.push_back(std::move(cols));
    out.parameter_count.push_back(contact.parameters.size());
  }
  return out;
}

void assemble_pose_sensitive_rows(const StateColumns& columns,
                                  std::span<const ContactSensitivity* const> contacts,
                                  PoseSensitiveRows& out) {
  out.valid = false;
  stack_contact_rows(columns, contacts, -1, out.rows.A, out.rows.b);
  const Eigen::Index m = out.rows.rows();
  if (m == 0) return;
  for (int k = 0; k < 6; ++k) {
    const double step = k >= 3 ? kRotationStep : kPositionStep;
    Eigen::MatrixXd& dA = out.dA[static_cast<std::size_t>(k)];
    Eigen::VectorXd& db = out.db[static_cast<std::size_t>(k)];
    // The moved rows first, then the difference in place: the same two
    // roundings per element as (moved - base) / step.
    stack_contact_rows(columns, contacts, k, dA, db);
    if (dA.rows() != m) return;
    dA -= out.rows.A;
    dA /= step;
    db -= out.rows.b;
    db /= step;
  }
  out.valid = true;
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
  Eigen::MatrixXd J, C;
  residual_covariance_of(sens, y, noise, rows, J, C);
  return C;
}

void residual_covariance_of(const PoseSensitiveRows& sens, const Eigen::VectorXd& y,
                            const PoseNoise& noise, Eigen::Index rows, Eigen::MatrixXd& J,
                            Eigen::MatrixXd& C) {
  if (!sens.valid || sens.rows.rows() != rows) {
    C.resize(0, 0);
    return;
  }
  J.resize(rows, 6);
  // noalias: the product goes straight into J and C (the same kernels and
  // values as through a temporary, without its allocation).
  for (std::size_t k = 0; k < 6; ++k)
    J.col(static_cast<Eigen::Index>(k)).noalias() = sens.db[k] - sens.dA[k] * y;
  Eigen::Matrix<double, 6, 1> variances;
  variances.head<3>().setConstant(noise.position_std * noise.position_std);
  variances.tail<3>().setConstant(noise.orientation_std * noise.orientation_std);
  C.noalias() = J * variances.asDiagonal() * J.transpose();
}

}  // namespace contactid
