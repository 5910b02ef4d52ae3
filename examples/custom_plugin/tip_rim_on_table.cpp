// tip_rim_on_table: a peg's tip rim resting on a flat table (the paper's
// eq. 12), written as a plugin outside the contactid tree.
//
// The tool frame G holds a peg of radius r whose tip face is centred at L
// along G's z axis; the table is the plane z_w = h. A leaning peg touches the
// table at the lowest point of its tip rim, in the direction
//   (cos a, sin a, 0) = -(a31, a32, 0) / hypot(a31, a32)      (in G)
// which is the world's down direction seen from the peg, projected onto the
// tip face; the pose gives it, so r, L and h enter linearly. With
// theta = (r, L, h):
//   q_g = r (cos a, sin a, 0) + L e_z      object side, in G
//   q_w = (x, y, h)                        environment side, in W
// Where on the table (x, y) the peg touches changes as it slides: the task
// pairs this model with the motion constraint fixed_in_object, under which
// environment coordinates vary freely, and the core eliminates them. One row
// per sample remains: a34 = h + hypot(a31, a32) r - a33 L.
#include <cmath>
#include <contactid/plugin_sdk.hpp>

namespace my_plugins {
namespace {

using namespace contactid;

// Below this |sin tilt| the peg stands upright and its whole rim touches:
// there is no single lowest point, so describe() declines the sample.
constexpr double kMinTilt = 1e-9;

// Parameters are shared by name with every other model of a task: the
// peg-in-hole models use these same three names.
const char* const kParameters[] = {"peg_radius", "peg_length", "surface_height"};
const CoordinateInfo kCoordinates[] = {{"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential}};

class TipRimOnTable final : public ContactModel {
 public:
  // Read by the registry (and by --list-plugins) before any object exists.
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("tip_rim_on_table",
                               "peg tip rim on a table, at its lowest point (outside plugin)")
            .parameters(kParameters)
            .coordinates(kCoordinates);
    return d;
  }
  const PluginDescriptor& descriptor() const override { return static_descriptor(); }

  // The buffers arrive zeroed: write only the non-zero entries.
  bool describe(const PoseView& pose, const ContactPointAffine& out) const override {
    const double a31 = pose.rotation[6], a32 = pose.rotation[7];
    const double tilt = std::hypot(a31, a32);
    if (!(tilt > kMinTilt)) return false;
    sdk::AffineViews v(out, 3, 2);
    v.object_parameters.col(0) = Eigen::Vector3d(-a31 / tilt, -a32 / tilt, 0.0);  // r (cos a, ...)
    v.object_parameters.col(1) = Eigen::Vector3d::UnitZ();                        // + L e_z
    v.env_parameters.col(2) = Eigen::Vector3d::UnitZ();                           // (., ., h)
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();                       // x
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();                       // y
    return true;
  }
};

}  // namespace
}  // namespace my_plugins

// The one exported symbol: the registry finds the plugin through it.
CONTACTID_EXPORT_CONTACT_MODEL(my_plugins::TipRimOnTable)
