// A contact of a task: a contact-model plugin paired with a motion-constraint
// plugin, which together decide the contact's unknowns and its rows.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "contactid/plugin_api.hpp"
#include "contactid/pose.hpp"

namespace contactid {

struct BoundContact {
  std::string name;  ///< instance name in the task ("c2")
  std::shared_ptr<const ContactModel> model;
  std::shared_ptr<const MotionConstraint> motion;
  std::vector<std::string> parameters;    ///< the model's global parameters
  std::vector<int> constant_coordinates;  ///< coordinate indices that are window constants
  std::vector<int> free_coordinates;      ///< coordinate indices eliminated per sample

  const PluginDescriptor& descriptor() const { return model->descriptor(); }
  /// Rows per sample: 3 minus the number of free directions.
  int rows_per_sample() const { return 3 - static_cast<int>(free_coordinates.size()); }
  /// Unknowns local to one segment: "<contact>.<coordinate>" of each constant coordinate.
  std::vector<std::string> local_names() const;
  /// Index among constant coordinates of the coordinate named `coordinate`, or -1.
  int constant_index(const std::string& coordinate) const;
};

/// Classifies the model's coordinates with the motion constraint. Throws
/// PluginError when the pair yields no rows (three or more free directions)
/// or when a plugin misbehaves.
BoundContact bind_contact(std::string name, std::shared_ptr<const ContactModel> model,
                          std::shared_ptr<const MotionConstraint> motion);

/// The most parameters, and the most coordinates, a contact model may
/// declare (contact_rows throws PluginError for more).
inline constexpr int kMaxContactColumns = 16;

/// The rows one contact gives at one pose, on the columns
/// [model parameters..., constant coordinates...]:  a * y = b.
struct ContactRows {
  /// At most kMaxContactColumns parameters plus as many constant coordinates.
  static constexpr int kMaxColumns = 2 * kMaxContactColumns;
  /// Storage inside the struct, bounded by kMaxColumns: contact_rows runs
  /// millions of times a run, and a heap block per call was a tenth of it.
  using Matrix = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxColumns>;

  int count = 0;  ///< 0 where the model is undefined at this pose
  Matrix a;       ///< 3 x (P + constant coordinates), rows past `count` zero; stale when count is 0
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

/// Closes the kinematic chain R q_g + p = q_w for one contact at one pose and
/// projects out the free coordinates with an orthonormal basis N of the left
/// null space of their directions F (DESIGN.md section 3):
///   N^T [R B_g - B_w, R G_obj, -G_env] y = N^T (c_w - R c_g - p).
/// N is chosen continuously in the pose (so that "row kind" i means the same
/// direction along a window): with one free direction f, n1 is the world
/// axis x (y when f is within 25 deg of x) made orthogonal to f and n2 = f x n1;
/// with two, n = normalised f1 x f2.
void contact_rows(const BoundContact& contact, const PoseMatrix& pose, ContactRows& rows);

}  // namespace contactid
