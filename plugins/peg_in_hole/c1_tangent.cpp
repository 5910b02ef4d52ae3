// Contact 1, tangency form (paper eq. 12, corrected): the tip rim touches the
// surface z_w = h at its lowest point, which the pose determines:
//   q_m = r (cos a, sin a, 0),  q_w = (x, y, h),  a = lowest rim direction.
// With x, y free this is one row per sample: a34 = h + s r - a33 L.
#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

const char* const kParameters[] = {kPegRadius, kPegLength, kSurfaceHeight};
const CoordinateInfo kCoordinates[] = {{"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential}};

class C1Tangent final : public PegContact<C1Tangent, c1_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c1_tangent",
                               "peg tip rim on the surface, contact at the lowest rim point")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .exact_condition(kC1ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView& pose, const ContactPointAffine& out) const override {
    Eigen::Vector3d low;
    if (!lowest_rim_direction(pose, low)) return false;
    sdk::AffineViews v(out, 3, 2);
    v.object_parameters.col(0) = low;                        // r (cos a, sin a, 0)
    v.object_parameters.col(1) = Eigen::Vector3d::UnitZ();   // + L e_z
    v.env_parameters.col(2) = Eigen::Vector3d::UnitZ();      // (., ., h)
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();  // x
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();  // y
    return true;
  }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C1Tangent)
