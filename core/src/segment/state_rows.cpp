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

// The state's rows at one pose from its contacts' rows there (rows_of(c) for
// the state's contacts[c]), laid out as build_state_system lays out one
// sample (contacts in order, each contact's rows in order, parameters added
// onto zero, constants assigned), so that the values are the same to the bit.
template <class RowsOf>
void stack_rows(const StateColumns& columns, std::size_t contacts, RowsOf rows_of,
                Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  Eigen::Index m = 0;
  for (std::size_t c = 0; c < contacts; ++c) m += rows_of(c).count;
  A.setZero(m, columns.unknown_count);
  b.resize(m);
  Eigen::Index row = 0;
  for (std::size_t c = 0; c < contacts; ++c) {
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

// stack_rows of the contacts' sensitivities: `moved` < 0 the rows at the
// pose itself, otherwise those at the pose moved along axis `moved`.
void stack_contact_rows(const StateColumns& columns,
                        std::span<const ContactSensitivity* const> contacts, int moved,
                        Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  stack_rows(
      columns, contacts.size(),
      [&](std::size_t c) -> const ContactRows& {
        return moved < 0 ? contacts[c]->at : contacts[c]->moved[static_cast<std::size_t>(moved)];
      },
      A, b);
}

// build_state_system's A and b for the state at one pose, into A and b.
void rows_at(const StateModel& state, const StateColumns& columns, const PoseMatrix& pose,
             std::vector<ContactRows>& scratch, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  scratch.resize(state.contacts.size());
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    contact_rows(state.contacts[c], pose, scratch[c]);
  stack_rows(
      columns, scratch.size(), [&](std::size_t c) -> const ContactRows& { return scratch[c]; }, A,
      b);
}

// state_columns without the names: the globals in first-use order (as
// StateModel::global_parameters), then each contact's constants (as
// state_layout(state, 1).local_column). Per-sample callers that need no
// names use it; building the name strings cost more than the rows.
StateColumns column_indices(const StateModel& state) {
  StateColumns out;
  std::vector<const std::string*> globals;
  for (const auto& contact : state.contacts) {
    std::vector<Eigen::Index> cols;
    for (const auto& p : contact.parameters) {
      const auto at = std::find_if(globals.begin(), globals.end(),
                                   [&](const std::string* g) { return *g == p; });
      cols.push_back(static_cast<Eigen::Index>(at - globals.begin()));
      if (at == globals.end()) globals.push_back(&p);
    }
    out.contact_columns.push_back(std::move(cols));
    out.parameter_count.push_back(contact.parameters.size());
  }
  auto local = static_cast<Eigen::Index>(globals.size());
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    for (std::size_t j = 0; j < state.contacts[c].constant_coordinates.size(); ++j)
      out.contact_columns[c].push_back(local++);
  out.unknown_count = local;
  return out;
}

// pose_sensitive_rows' A, b, dA, db and valid, without names, kinds or
// instruments.
void sensitive_rows_only(const StateModel& state, const StateColumns& columns,
                         const PoseMatrix& pose, std::vector<ContactSensitivity>& sensitivities,
                         PoseSensitiveRows& out) {
  sensitivities.resize(state.contacts.size());
  std::vector<const ContactSensitivity*> contacts(state.contacts.size());
  for (std::size_t c = 0; c < state.contacts.size(); ++c) {
    contact_sensitivity(state.contacts[c], pose, sensitivities[c]);
    contacts[c] = &sensitivities[c];
  }
  assemble_pose_sensitive_rows(columns, contacts, out);
}

}  // namespace

StateRows state_rows(const StateModel& state, std::span<const PoseMatrix> poses) {
  const SegmentPoses run{poses, 0};
  LinearSystem sys =
      build_state_system(state, std::span<const SegmentPoses>(&run, 1), Instruments::omitted);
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
  std::vector<ContactSensitivity> sensitivities;
  PoseSensitiveRows out;
  sensitive_rows_only(state, columns, pose, sensitivities, out);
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

void rows_at_pose(const StateModel& state, const StateColumns& columns, const PoseMatrix& pose,
                  std::vector<ContactRows>& scratch, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  rows_at(state, columns, pose, scratch, A, b);
}

StateColumns state_columns(const StateModel& state) {
  StateColumns out = column_indices(state);
  out.unknowns = state_layout(state, 1).names();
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

RowNoiseShift pose_noise_shift(const StateModel& state, const PoseMatrix& pose,
                               const Eigen::Matrix<double, 6, 6>& factor) {
  RowNoiseShift out;
  // The rows without names, kinds or instruments (only A and b are used).
  const StateColumns columns = column_indices(state);
  std::vector<ContactRows> scratch;
  Eigen::MatrixXd base_A, plus_A, minus_A;
  Eigen::VectorXd base_b, plus_b, minus_b;
  rows_at(state, columns, pose, scratch, base_A, base_b);
  if (base_A.rows() == 0) return out;
  out.A = Eigen::MatrixXd::Zero(base_A.rows(), base_A.cols());
  out.b = Eigen::VectorXd::Zero(base_A.rows());
  for (int j = 0; j < 6; ++j) {
    const double length = factor.col(j).norm();
    if (!(length > 0.0)) continue;
    // A unit step along the direction, scaled back by its length squared.
    const Eigen::Matrix<double, 6, 1> step = kCurvatureStep * factor.col(j) / length;
    rows_at(state, columns, moved_along(pose, step), scratch, plus_A, plus_b);
    rows_at(state, columns, moved_along(pose, -step), scratch, minus_A, minus_b);
    if (plus_A.rows() != base_A.rows() || minus_A.rows() != base_A.rows()) return out;
    const double weight = 0.5 * length * length / (kCurvatureStep * kCurvatureStep);
    out.A += weight * (plus_A - 2.0 * base_A + minus_A);
    out.b += weight * (plus_b - 2.0 * base_b + minus_b);
  }
  out.valid = true;
  return out;
}

Eigen::MatrixXd residual_covariance(const StateModel& state, const PoseMatrix& pose,
                                    const Eigen::VectorXd& y, const PoseNoise& noise,
                                    Eigen::Index rows) {
  // Only A, b and their derivatives are read: no names, kinds or instruments.
  std::vector<ContactSensitivity> sensitivities;
  PoseSensitiveRows sens;
  sensitive_rows_only(state, column_indices(state), pose, sensitivities, sens);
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
