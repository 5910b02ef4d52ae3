// The cylinder's side lies across the box's top edge, the line
// (x, corner_y, corner_z) along W's x axis, tangency form. Two lines touch
// along their common normal d (edge_to_axis_direction, known from the pose),
// so the contact point is r d below the axis:
//   q_g = r (-R^T d) + w e_z,  q_w = (x, corner_y, corner_z).
// -R^T d lies in G's xy plane (d is normal to the axis). Where along the
// cylinder (w) and along the edge (x) it touches varies freely under
// "slide_along_edge": one row per sample, d.p = r + d_y corner_y + d_z corner_z,
// which determines r and the edge once the cylinder rocks about the edge.
#include "cylinder_geometry.hpp"

namespace contactid::cylinder {
namespace {

const char* const kParameters[] = {kCylinderRadius, kCornerY, kCornerZ};
const CoordinateInfo kCoordinates[] = {{"w", Side::object, CoordinateKind::axial},
                                       {"x", Side::environment, CoordinateKind::axial}};

class CylinderOnEdge final : public ContactModel {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("cylinder_on_edge",
                               "cylinder's side across a fixed edge along the world's x axis")
            .parameters(kParameters)
            .coordinates(kCoordinates);
    return d;
  }
  const PluginDescriptor& descriptor() const override { return static_descriptor(); }

  bool describe(const PoseView& pose, const ContactPointAffine& out) const override {
    Eigen::Vector3d d;
    if (!edge_to_axis_direction(pose, d)) return false;
    sdk::AffineViews v(out, 3, 2);
    v.object_parameters.col(0) = -(sdk::rotation(pose).transpose() * d);  // r (-R^T d)
    v.env_parameters.col(1) = Eigen::Vector3d::UnitY();                   // corner_y
    v.env_parameters.col(2) = Eigen::Vector3d::UnitZ();                   // corner_z
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitZ();               // w along the axis
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitX();               // x along the edge
    return true;
  }
};

}  // namespace
}  // namespace contactid::cylinder

CONTACTID_EXPORT_CONTACT_MODEL(contactid::cylinder::CylinderOnEdge)
