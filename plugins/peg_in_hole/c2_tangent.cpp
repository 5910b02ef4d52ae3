// Contact 2, tangency form (paper eq. 13, corrected): the hole's near rim
// point (x, y, h) touches the peg's side on its underside generator:
//   q_m = r (cos a, sin a, 0) + w e_z,  q_w = (x, y, h),  a = lowest direction.
// w (along the peg axis) is free under "pivot_on_edge", which removes L: two
// rows per sample in r, h and the rim point (x, y).
#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

const char* const kParameters[] = {kPegRadius, kSurfaceHeight};
const CoordinateInfo kCoordinates[] = {{"w", Side::object, CoordinateKind::axial},
                                       {"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential}};

class C2Tangent final : public PegContact<C2Tangent, c2_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c2_tangent",
                               "hole rim on the peg's side, on its underside generator")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .point_label("rim")
            .exact_condition(kC2ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView& pose, const ContactPointAffine& out) const override {
    Eigen::Vector3d low;
    if (!lowest_rim_direction(pose, low)) return false;
    sdk::AffineViews v(out, 2, 3);
    v.object_parameters.col(0) = low;
    v.env_parameters.col(1) = Eigen::Vector3d::UnitZ();
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitZ();  // w along the peg axis
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(2) = Eigen::Vector3d::UnitY();
    return true;
  }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C2Tangent)
