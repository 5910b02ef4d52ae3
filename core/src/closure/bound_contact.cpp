#include "contactid/closure/bound_contact.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <span>
#include <sstream>

#include "contactid/errors.hpp"

namespace contactid {

std::vector<std::string> BoundContact::local_names() const {
  std::vector<std::string> names;
  const auto& d = descriptor();
  for (int j : constant_coordinates) names.push_back(name + "." + d.coordinates[j].name);
  return names;
}

int BoundContact::constant_index(const std::string& coordinate) const {
  const auto& d = descriptor();
  for (std::size_t i = 0; i < constant_coordinates.size(); ++i)
    if (coordinate == d.coordinates[constant_coordinates[i]].name) return static_cast<int>(i);
  return -1;
}

BoundContact bind_contact(std::string name, std::shared_ptr<const ContactModel> model,
                          std::shared_ptr<const MotionConstraint> motion) {
  BoundContact c;
  c.name = std::move(name);
  const auto& d = model->descriptor();
  for (std::uint32_t i = 0; i < d.parameter_count; ++i) c.parameters.emplace_back(d.parameters[i]);
  std::vector<std::uint8_t> constant(d.coordinate_count, 0);
  try {
    motion->classify(std::span<const CoordinateInfo>(d.coordinates, d.coordinate_count), constant);
  } catch (const std::exception& e) {
    throw PluginError("motion constraint '" + std::string(motion->descriptor().name) +
                      "' failed to classify the coordinates of '" + d.name + "': " + e.what());
  }
  for (std::uint32_t j = 0; j < d.coordinate_count; ++j)
    (constant[j] ? c.constant_coordinates : c.free_coordinates).push_back(static_cast<int>(j));
  c.model = std::move(model);
  c.motion = std::move(motion);
  if (c.rows_per_sample() <= 0)
    throw PluginError("contact '" + c.name + "': model '" + d.name + "' with motion '" +
                      c.motion->descriptor().name + "' leaves " +
                      std::to_string(c.free_coordinates.size()) +
                      " free directions and so gives no constraint rows");
  return c;
}

namespace {

// Directions of a contact's free coordinates in the world: bind_contact
// leaves at most two, but a BoundContact assembled by hand may hold up to
// every coordinate.
using FreeDirections =
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxContactColumns>;

// Orthonormal basis of the complement of span(F), continuous in F (see header).
int null_space_basis(const FreeDirections& F, Eigen::Matrix3d& N) {
  const auto k = F.cols();
  if (k == 0) {
    N.setIdentity();
    return 3;
  }
  if (k == 1) {
    const Eigen::Vector3d f = F.col(0).normalized();
    Eigen::Vector3d ref =
        std::abs(f.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d n1 = (ref - ref.dot(f) * f).normalized();
    N.col(0) = n1;
    N.col(1) = f.cross(n1);
    return 2;
  }
  const Eigen::Vector3d n = F.col(0).cross(F.col(1));
  const double norm = n.norm();
  if (!(norm > 1e-12 * F.col(0).norm() * F.col(1).norm())) return -1;
  N.col(0) = n / norm;
  return 1;
}

// The buffers describe() fills, each followed by a guard of sentinel values,
// so that a plugin writing more rows or columns than its descriptor declares
// overwrites a guard (and is reported) instead of a neighbouring buffer, which
// would give wrong rows silently, or the stack. Only the buffers for the
// descriptor's P and K and their guards are prepared and checked, not the
// whole storage (sized for the largest P and K): this runs once per contact
// and pose, and filling and scanning all of it was most of contact_rows'
// time. An overrun runs through the guard right after its buffer, so it is
// still caught; the storage beyond the last guard only keeps a plugin that
// writes further still off the stack.
class DescribeBuffers {
 public:
  static constexpr int kMaxColumns = kMaxContactColumns;

  DescribeBuffers(int P, int K) {
    const int sizes[kSections] = {3, 3 * P, 3, 3 * P, 3 * K};
    int at = 0;
    for (int i = 0; i < kSections; ++i) {
      begin_[i] = at;
      end_[i] = at + sizes[i];
      at = end_[i] + kGuard;
      // The buffers arrive zeroed.
      std::fill(storage_.begin() + begin_[i], storage_.begin() + end_[i], 0.0);
      std::fill(storage_.begin() + end_[i], storage_.begin() + at,
                std::bit_cast<double>(kSentinel));
    }
  }

  ContactPointAffine affine() {
    return ContactPointAffine{section(0), section(1), section(2), section(3), section(4)};
  }

  /// The name of the first buffer whose guard was written, or nullptr.
  const char* overrun() const {
    for (int i = 0; i < kSections; ++i)
      for (int j = end_[i]; j < end_[i] + kGuard; ++j)
        if (std::bit_cast<std::uint64_t>(storage_[j]) != kSentinel) return kNames[i];
    return nullptr;
  }

  /// The name of the first buffer holding a NaN or infinity, or nullptr.
  const char* non_finite() const {
    for (int i = 0; i < kSections; ++i)
      for (int j = begin_[i]; j < end_[i]; ++j)
        if (!std::isfinite(storage_[j])) return kNames[i];
    return nullptr;
  }

 private:
  static constexpr int kSections = 5;
  static constexpr int kGuard = 4;
  // A quiet NaN with a payload no arithmetic produces.
  static constexpr std::uint64_t kSentinel = 0x7ff8c0ffee15dead;
  static constexpr const char* kNames[kSections] = {
      "object_offset (c_g)", "object_parameters (B_g)", "env_offset (c_w)", "env_parameters (B_w)",
      "coordinate_columns (G)"};

  double* section(int i) { return storage_.data() + begin_[i]; }

  // Left uninitialised: the constructor prepares the part P and K use.
  std::array<double, 6 + 9 * kMaxColumns + 2 * kSections * kGuard> storage_;
  int begin_[kSections] = {};
  int end_[kSections] = {};
};

std::string plugin_at(const BoundContact& contact, const PoseMatrix& pose) {
  std::ostringstream text;
  text << std::setprecision(10) << "plugin '" << contact.descriptor().name << "' (contact '"
       << contact.name << "') at the pose of t = " << pose.t;
  return text.str();
}

// The ABI asks describe() to let no exception escape; one that does is
// reported as the plugin's failure, not as an internal error of the core.
bool call_describe(const BoundContact& contact, const PoseMatrix& pose,
                   const ContactPointAffine& out) {
  try {
    return contact.model->describe(pose.view(), out);
  } catch (const std::exception& e) {
    throw PluginError(plugin_at(contact, pose) + ": describe() threw: " + e.what());
  } catch (...) {
    throw PluginError(plugin_at(contact, pose) + ": describe() threw a non-standard exception");
  }
}

}  // namespace

void contact_rows(const BoundContact& contact, const PoseMatrix& pose, ContactRows& rows) {
  const auto& d = contact.descriptor();
  const int P = static_cast<int>(d.parameter_count);
  const int K = static_cast<int>(d.coordinate_count);
  if (P > kMaxContactColumns || K > kMaxContactColumns)
    throw PluginError(std::string("plugin '") + d.name +
                      "' declares too many parameters or coordinates (max " +
                      std::to_string(kMaxContactColumns) + ")");
  rows.count = 0;
  if (pose.excluded) return;
  DescribeBuffers buffers(P, K);
  const ContactPointAffine out = buffers.affine();
  const bool defined = call_describe(contact, pose, out);
  if (const char* overrun = buffers.overrun())
    throw PluginError(plugin_at(contact, pose) + ": describe() wrote past the end of " + overrun +
                      " (more rows or columns than the descriptor's " + std::to_string(P) +
                      " parameters and " + std::to_string(K) + " coordinates)");
  if (!defined) return;
  if (const char* bad = buffers.non_finite())
    throw PluginError(plugin_at(contact, pose) + ": describe() returned a non-finite value " +
                      "(NaN or infinity) in " + bad);

  const Eigen::Matrix3d R = pose.R();
  const Eigen::Vector3d p = pose.p();
  Eigen::Map<const Eigen::Vector3d> c_g(out.object_offset), c_w(out.env_offset);
  Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> B_g(out.object_parameters, 3, P),
      B_w(out.env_parameters, 3, P), G(out.coordinate_columns, 3, K);

  auto in_world = [&](int j) -> Eigen::Vector3d {
    return d.coordinates[j].side == Side::object ? Eigen::Vector3d(R * G.col(j))
                                                 : Eigen::Vector3d(-G.col(j));
  };
  const auto free_count = static_cast<Eigen::Index>(contact.free_coordinates.size());
  FreeDirections F(3, free_count);
  for (Eigen::Index i = 0; i < free_count; ++i)
    F.col(i) = in_world(contact.free_coordinates[static_cast<std::size_t>(i)]);
  Eigen::Matrix3d N;
  const int m = null_space_basis(F, N);
  if (m <= 0) return;  // degenerate free directions at this pose: no information

  // No temporaries (each would be a heap block of dynamic size): the product
  // goes straight into its place, then B_w is subtracted, the same two
  // roundings per element as R * B_g - B_w.
  const int kc = static_cast<int>(contact.constant_coordinates.size());
  ContactRows::Matrix full(3, P + kc);
  full.leftCols(P).noalias() = R * B_g;
  full.leftCols(P) -= B_w;
  for (int i = 0; i < kc; ++i) full.col(P + i) = in_world(contact.constant_coordinates[i]);
  const Eigen::Vector3d rhs = c_w - R * c_g - p;

  rows.a.resize(3, P + kc);
  rows.a.setZero();
  rows.a.topRows(m).noalias() = N.leftCols(m).transpose() * full;
  rows.b.setZero();
  rows.b.head(m).noalias() = N.leftCols(m).transpose() * rhs;
  rows.count = m;
}

}  // namespace contactid
