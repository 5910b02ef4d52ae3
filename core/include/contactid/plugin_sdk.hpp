// Conveniences for plugin authors on top of plugin_api.hpp: Eigen views of the
// plain buffers. Header-only, so a plugin depends on nothing but the ABI.
#pragma once

#include <Eigen/Core>

#include "contactid/plugin_api.hpp"

namespace contactid::sdk {

/// The layout of PoseView::rotation.
using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

/// R of the pose, as an Eigen matrix (a view: valid while `pose` is).
inline Eigen::Map<const RowMajor3> rotation(const PoseView& pose) {
  return Eigen::Map<const RowMajor3>(pose.rotation);
}
/// p of the pose, as an Eigen vector (a view: valid while `pose` is).
inline Eigen::Map<const Eigen::Vector3d> position(const PoseView& pose) {
  return Eigen::Map<const Eigen::Vector3d>(pose.position);
}

/// Writable views of a ContactPointAffine for a model with P parameters and
/// K coordinates, e.g. in describe():
///
///   sdk::AffineViews v(out, 3, 2);
///   v.object_parameters.col(1) = Eigen::Vector3d::UnitZ();  // q_g += theta_1 e_z
///   v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX(); // q += z_0 e_x
///
/// Pass the descriptor's counts: the views do not check them. The buffers
/// arrive zeroed, so only non-zero entries need writing.
struct AffineViews {
  Eigen::Map<Eigen::Vector3d> object_offset;
  Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>> object_parameters;
  Eigen::Map<Eigen::Vector3d> env_offset;
  Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>> env_parameters;
  Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>> coordinate_columns;

  AffineViews(const ContactPointAffine& out, Eigen::Index parameters, Eigen::Index coordinates)
      : object_offset(out.object_offset),
        object_parameters(out.object_parameters, 3, parameters),
        env_offset(out.env_offset),
        env_parameters(out.env_parameters, 3, parameters),
        coordinate_columns(out.coordinate_columns, 3, coordinates) {}
};

namespace detail {
/// A descriptor with a name, kind and description and nothing else.
constexpr PluginDescriptor bare_descriptor(const char* name, PluginKind kind,
                                           const char* description) {
  return PluginDescriptor{name,    kind, description, nullptr, 0, nullptr, 0,
                          nullptr, 0,    nullptr,     nullptr, 0, 0};
}
}  // namespace detail

/// A contact model's descriptor, built by field name, each array's length
/// taken from the array itself, so that no count is kept in step by hand:
///
///   const char* const kParameters[] = {"peg_radius", "surface_height"};
///   const CoordinateInfo kCoordinates[] = {{"x", Side::environment, CoordinateKind::tangential}};
///   static const PluginDescriptor d = sdk::ContactDescriptor("my_contact", "one line")
///                                         .parameters(kParameters)
///                                         .coordinates(kCoordinates)
///                                         .exact_condition(kExactParameters, 1);
///
/// What is not set stays empty (null and 0): no parameters, coordinates,
/// derived quantities, point label or exact condition.
class ContactDescriptor {
 public:
  constexpr ContactDescriptor(const char* name, const char* description)
      : d_(detail::bare_descriptor(name, PluginKind::contact_model, description)) {}

  template <std::uint32_t N>
  constexpr ContactDescriptor& parameters(const char* const (&names)[N]) {
    d_.parameters = names;
    d_.parameter_count = N;
    return *this;
  }
  template <std::uint32_t N>
  constexpr ContactDescriptor& coordinates(const CoordinateInfo (&coordinates)[N]) {
    d_.coordinates = coordinates;
    d_.coordinate_count = N;
    return *this;
  }
  template <std::uint32_t N>
  constexpr ContactDescriptor& derived(const char* const (&names)[N]) {
    d_.derived = names;
    d_.derived_count = N;
    return *this;
  }
  constexpr ContactDescriptor& point_label(const char* label) {
    d_.point_label = label;
    return *this;
  }
  /// The exact condition's parameters (in its argument order) and how many
  /// residuals it gives per pose.
  template <std::uint32_t N>
  constexpr ContactDescriptor& exact_condition(const char* const (&parameters)[N],
                                               std::uint32_t residuals) {
    d_.exact_parameters = parameters;
    d_.exact_parameter_count = N;
    d_.exact_residual_count = residuals;
    return *this;
  }

  constexpr operator PluginDescriptor() const { return d_; }

 private:
  PluginDescriptor d_;
};

/// The descriptor of a motion constraint, which has no parameters,
/// coordinates, derived quantities, point label or exact condition:
///
///   static const PluginDescriptor d = sdk::motion_descriptor("my_motion", "...");
constexpr PluginDescriptor motion_descriptor(const char* name, const char* description) {
  return detail::bare_descriptor(name, PluginKind::motion_constraint, description);
}

}  // namespace contactid::sdk
