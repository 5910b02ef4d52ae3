// The anticipated motion of a cylinder lying across an edge: it slides along
// its own axis and along the edge, without spinning about its axis. Axial
// coordinates (on either side) vary freely; tangential ones, such as the
// contact's position around the cylinder, keep their value over a window.
#include "contactid/plugin_sdk.hpp"

namespace contactid::cylinder {
namespace {

class SlideAlongEdge final : public MotionConstraint {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d = sdk::motion_descriptor(
        "slide_along_edge",
        "contact point sliding along a line of the object and a line of the environment");
    return d;
  }
  const PluginDescriptor& descriptor() const override { return static_descriptor(); }

  void classify(std::span<const CoordinateInfo> coordinates,
                std::span<std::uint8_t> window_constant) const override {
    for (std::size_t j = 0; j < coordinates.size(); ++j)
      window_constant[j] = coordinates[j].kind == CoordinateKind::tangential ? 1 : 0;
  }
};

}  // namespace
}  // namespace contactid::cylinder

CONTACTID_EXPORT_MOTION_CONSTRAINT(contactid::cylinder::SlideAlongEdge)
