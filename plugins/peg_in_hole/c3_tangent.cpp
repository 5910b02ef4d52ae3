// Contact 3, tangency form (paper eq. 14, corrected): the tip rim's highest
// (leading) point touches the hole wall on a vertical line (x, y, z):
//   q_m = r (cos a, sin a, 0),  (cos a, sin a) = +(a31, a32)/s,  q_w = (x, y, z).
// z free under "slide_along_axis": two rows per sample in r, L, x, y.
#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

const char* const kParameters[] = {kPegRadius, kPegLength};
const CoordinateInfo kCoordinates[] = {{"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential},
                                       {"z", Side::environment, CoordinateKind::axial}};

class C3Tangent final : public PegContact<C3Tangent, c3_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c3_tangent", "peg tip rim's leading point on the hole wall")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .point_label("rim")
            .exact_condition(kC3ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView& pose, const ContactPointAffine& out) const override {
    Eigen::Vector3d low;
    if (!lowest_rim_direction(pose, low)) return false;
    sdk::AffineViews v(out, 2, 3);
    v.object_parameters.col(0) = -low;  // the leading point is opposite the lowest
    v.object_parameters.col(1) = Eigen::Vector3d::UnitZ();
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();
    v.coordinate_columns.col(2) = Eigen::Vector3d::UnitZ();
    return true;
  }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C3Tangent)
