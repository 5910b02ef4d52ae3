// A state's constraint rows along a whole run of samples, built once, so that
// every moving window is a contiguous block of them; and the covariance the
// pose noise gives a sample's residual rows.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/segment/pose_noise.hpp"

namespace contactid {

struct StateRows {
  std::vector<std::string> unknowns;  ///< one segment's layout: globals, then locals
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  std::vector<int> row_kind;
  /// Rows of sample i are [offset[i], offset[i + 1]); size samples + 1.
  std::vector<Eigen::Index> offset;

  std::size_t samples() const { return offset.empty() ? 0 : offset.size() - 1; }
  Eigen::Index rows_of(std::size_t i) const { return offset[i + 1] - offset[i]; }
};

/// The rows of `state` at every pose, as one segment (window constants shared).
StateRows state_rows(const StateModel& state, std::span<const PoseMatrix> poses);

/// The rows of `state` at one pose (one segment's layout) and their
/// derivatives in the pose: dA[k], db[k] by position axis k (k < 3) and by
/// world-frame rotation-vector axis k - 3, by forward differences (any
/// plugin, no derivatives needed from it). `valid` is false where the model
/// gives no rows or the number of rows changes under the perturbation (the
/// model is undefined nearby).
struct PoseSensitiveRows {
  bool valid = false;
  LinearSystem rows;
  std::array<Eigen::MatrixXd, 6> dA;
  std::array<Eigen::VectorXd, 6> db;
};
PoseSensitiveRows pose_sensitive_rows(const StateModel& state, const PoseMatrix& pose);

/// What pose_sensitive_rows needs from one contact: its rows at the pose and
/// at the six poses it is moved to for the forward differences. A state's
/// rows at one pose are its contacts' rows stacked, so contacts shared by
/// several states (c2 and c3 of c23) are evaluated once per pose and every
/// state is assembled from them (assemble_pose_sensitive_rows). Kept between
/// calls, the buffers are reused: no allocation once their sizes are known.
struct ContactSensitivity {
  ContactRows at;
  std::array<ContactRows, 6> moved;  ///< position axes 0..2, then rotation axes
};
void contact_sensitivity(const BoundContact& contact, const PoseMatrix& pose,
                         ContactSensitivity& out);

/// Where each contact's columns go in its state's one-segment layout,
/// computed once per state (the name look-ups are what made building one
/// pose's rows cost more than the plugins' work).
struct StateColumns {
  std::vector<std::string> unknowns;  ///< state_layout(state, 1).names()
  /// The number of unknowns, also where the names are not made.
  Eigen::Index unknown_count = 0;
  /// Per contact: its parameters' columns, then its constant coordinates'
  /// columns, in the order of ContactRows::a.
  std::vector<std::vector<Eigen::Index>> contact_columns;
  std::vector<std::size_t> parameter_count;  ///< per contact
};
StateColumns state_columns(const StateModel& state);

/// A and b of `state` at one pose (no names, kinds, instruments or
/// derivatives), with `columns` from state_columns(state) and `scratch` kept
/// by the caller: for evaluating the rows at many poses. The same values as
/// pose_sensitive_rows' rows.
void rows_at_pose(const StateModel& state, const StateColumns& columns, const PoseMatrix& pose,
                  std::vector<ContactRows>& scratch, Eigen::MatrixXd& A, Eigen::VectorXd& b);

/// pose_sensitive_rows of a state from its contacts' sensitivities
/// (contacts[c] for the state's contacts[c]), the same values; only A and b
/// of out.rows are filled (no names, kinds or instruments), and `out` keeps
/// its storage from call to call.
void assemble_pose_sensitive_rows(const StateColumns& columns,
                                  std::span<const ContactSensitivity* const> contacts,
                                  PoseSensitiveRows& out);

/// residual_covariance from rows already made sensitive (valid, with `rows`
/// rows; otherwise C is left empty), into C and the scratch J, reusing their
/// storage: the same values as residual_covariance.
void residual_covariance_of(const PoseSensitiveRows& sens, const Eigen::VectorXd& y,
                            const PoseNoise& noise, Eigen::Index rows, Eigen::MatrixXd& J,
                            Eigen::MatrixXd& C);

/// The pose moved by delta: position + delta[0..2], rotation exp(delta[3..5]) R
/// (world frame), the parametrisation of pose_sensitive_rows and of the pose
/// noise's covariance.
PoseMatrix moved_along(const PoseMatrix& pose, const Eigen::Matrix<double, 6, 1>& delta);

/// The expected shift of the rows under pose noise of covariance F F^T, to
/// second order: E[b - A y] at a noisy pose = (b - A y) + (shift_b - shift_A y)
/// with shift = 1/2 sum_j d^2(rows)/dt^2 along the pose direction F e_j
/// (columns of F: position in m, then world-frame rotation vector in rad, as
/// pose_sensitive_rows; central differences). Subtracting it removes the
/// O(noise^2) bias that the rows' curvature in the pose (the lowest rim point
/// turns with the tilt) gives an estimate. `valid` as for pose_sensitive_rows.
struct RowNoiseShift {
  bool valid = false;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};
RowNoiseShift pose_noise_shift(const StateModel& state, const PoseMatrix& pose,
                               const Eigen::Matrix<double, 6, 6>& factor);

/// Covariance of the residual rows b - A y of `state` at `pose`, to first
/// order in the pose noise: J diag(sp^2 I3, so^2 I3) J^T with J the
/// derivative of the rows in the pose (pose_sensitive_rows). Empty when the number of rows changes
/// under the perturbation (the model is undefined nearby) or differs from `rows`.
Eigen::MatrixXd residual_covariance(const StateModel& state, const PoseMatrix& pose,
                                    const Eigen::VectorXd& y, const PoseNoise& noise,
                                    Eigen::Index rows);

}  // namespace contactid
