// Contact 1, fixed-point form: a point (u, v, 0) of the tip plane, fixed in M
// under the "fixed_in_object" motion, touches the surface z_w = h:
//   q_m = (u, v, 0),  q_w = (x, y, h);  peg_radius = hypot(u, v).
// One row per sample: a31 u + a32 v + a33 L + a34 = h. Only the third row of
// R enters, so u and v are separable only if the peg rocks about two axes.
#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

const char* const kParameters[] = {kPegLength, kSurfaceHeight};
const CoordinateInfo kCoordinates[] = {{"u", Side::object, CoordinateKind::tangential},
                                       {"v", Side::object, CoordinateKind::tangential},
                                       {"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential}};
const char* const kDerived[] = {kPegRadius};

class C1Fixed final : public PegContact<C1Fixed, c1_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c1_fixed",
                               "peg tip rim on the surface, contact point fixed on the peg")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .derived(kDerived)
            .exact_condition(kC1ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView&, const ContactPointAffine& out) const override {
    sdk::AffineViews v(out, 2, 4);
    v.object_parameters.col(0) = Eigen::Vector3d::UnitZ();  // L e_z
    v.env_parameters.col(1) = Eigen::Vector3d::UnitZ();     // h
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();
    v.coordinate_columns.col(2) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(3) = Eigen::Vector3d::UnitY();
    return true;
  }

  void derive(std::span<const double>, std::span<const double> coordinates,
              std::span<double> values, std::span<double> jacobian) const override {
    derive_radius_from_uv(2, coordinates, values, jacobian);
  }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C1Fixed)
