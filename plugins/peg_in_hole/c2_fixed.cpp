// Contact 2, fixed-point form: the rim point (x, y, h), fixed in W, touches a
// line of the peg's side fixed in M (the paper's anticipated motion: sliding
// across the rim without rotating about the axis):
//   q_m = (u, v, 0) + w e_z,  q_w = (x, y, h);  peg_radius = hypot(u, v).
#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

const char* const kParameters[] = {kSurfaceHeight};
const CoordinateInfo kCoordinates[] = {{"u", Side::object, CoordinateKind::tangential},
                                       {"v", Side::object, CoordinateKind::tangential},
                                       {"w", Side::object, CoordinateKind::axial},
                                       {"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential}};
const char* const kDerived[] = {kPegRadius};

class C2Fixed final : public PegContact<C2Fixed, c2_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c2_fixed", "hole rim point on a fixed line of the peg's side")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .derived(kDerived)
            .point_label("rim")
            .exact_condition(kC2ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView&, const ContactPointAffine& out) const override {
    sdk::AffineViews v(out, 1, 5);
    v.env_parameters.col(0) = Eigen::Vector3d::UnitZ();
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();
    v.coordinate_columns.col(2) = Eigen::Vector3d::UnitZ();
    v.coordinate_columns.col(3) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(4) = Eigen::Vector3d::UnitY();
    return true;
  }

  void derive(std::span<const double>, std::span<const double> coordinates,
              std::span<double> values, std::span<double> jacobian) const override {
    derive_radius_from_uv(1, coordinates, values, jacobian);
  }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C2Fixed)
