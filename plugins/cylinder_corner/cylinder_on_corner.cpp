// The cylinder's side rests on the box's top corner C (the paper's Fig. 1),
// fixed-point form: while the operator pivots the cylinder on the corner and
// slides it along its axis without spinning it about that axis, the contact
// point stays on one generator of the side:
//   q_g = (u, v, 0) + w e_z,  q_w = (corner_x, corner_y, corner_z);
//   cylinder_radius = hypot(u, v).
// Under "pivot_on_edge" u and v are window constants and w varies freely:
// two rows per sample in the corner and (u, v). The direction to the corner
// is not known from the pose (it depends on C), hence no tangency form; u and
// v separate only if the cylinder pivots about two axes.
#include <algorithm>

#include "cylinder_geometry.hpp"

namespace contactid::cylinder {
namespace {

const char* const kParameters[] = {kCornerX, kCornerY, kCornerZ};
const CoordinateInfo kCoordinates[] = {{"u", Side::object, CoordinateKind::tangential},
                                       {"v", Side::object, CoordinateKind::tangential},
                                       {"w", Side::object, CoordinateKind::axial}};
const char* const kDerived[] = {kCylinderRadius};

class CylinderOnCorner final : public ContactModel {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("cylinder_on_corner",
                               "cylinder's side on a fixed corner, contact on one generator")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .derived(kDerived);
    return d;
  }
  const PluginDescriptor& descriptor() const override { return static_descriptor(); }

  bool describe(const PoseView&, const ContactPointAffine& out) const override {
    sdk::AffineViews v(out, 3, 3);
    v.env_parameters = Eigen::Matrix3d::Identity();      // q_w = C
    v.coordinate_columns = Eigen::Matrix3d::Identity();  // (u, v, w) in G
    return true;
  }

  // cylinder_radius = hypot(u, v); the jacobian's columns are
  // [corner_x, corner_y, corner_z, u, v, w].
  void derive(std::span<const double>, std::span<const double> coordinates,
              std::span<double> values, std::span<double> jacobian) const override {
    const double u = coordinates[0], v = coordinates[1];
    const double radius = std::hypot(u, v);
    values[0] = radius;
    std::fill(jacobian.begin(), jacobian.end(), 0.0);
    jacobian[3] = radius > 0 ? u / radius : 0.0;
    jacobian[4] = radius > 0 ? v / radius : 0.0;
  }
};

}  // namespace
}  // namespace contactid::cylinder

CONTACTID_EXPORT_CONTACT_MODEL(contactid::cylinder::CylinderOnCorner)
