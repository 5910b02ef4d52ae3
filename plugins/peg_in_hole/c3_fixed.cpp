// Contact 3, fixed-point form: a rim point (u, v, 0) fixed in M slides along a
// vertical line (x, y, z) of the hole wall (the paper's anticipated motion):
//   q_m = (u, v, 0),  q_w = (x, y, z);  peg_radius = hypot(u, v).
#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

const char* const kParameters[] = {kPegLength};
const CoordinateInfo kCoordinates[] = {{"u", Side::object, CoordinateKind::tangential},
                                       {"v", Side::object, CoordinateKind::tangential},
                                       {"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential},
                                       {"z", Side::environment, CoordinateKind::axial}};
const char* const kDerived[] = {kPegRadius};

class C3Fixed final : public PegContact<C3Fixed, c3_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c3_fixed",
                               "peg rim point fixed on the peg sliding along the hole wall")
            .parameters(kParameters)
            .coordinates(kCoordinates)
            .derived(kDerived)
            .point_label("rim")
            .exact_condition(kC3ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView&, const ContactPointAffine& out) const override {
    sdk::AffineViews v(out, 1, 5);
    v.object_parameters.col(0) = Eigen::Vector3d::UnitZ();
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();
    v.coordinate_columns.col(2) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(3) = Eigen::Vector3d::UnitY();
    v.coordinate_columns.col(4) = Eigen::Vector3d::UnitZ();
    return true;
  }

  void derive(std::span<const double>, std::span<const double> coordinates,
              std::span<double> values, std::span<double> jacobian) const override {
    derive_radius_from_uv(1, coordinates, values, jacobian);
  }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C3Fixed)
