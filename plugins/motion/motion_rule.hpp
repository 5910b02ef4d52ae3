// A motion constraint as a rule over (side, kind) of each contact coordinate:
// which coordinates an anticipated motion keeps constant over a window.
#pragma once

#include "contactid/plugin_sdk.hpp"

namespace contactid::motion {

struct Rule {
  bool object_tangential;
  bool object_axial;
  bool environment_tangential;
  bool environment_axial;

  bool constant(const CoordinateInfo& c) const {
    const bool tangential = c.kind == CoordinateKind::tangential;
    if (c.side == Side::object) return tangential ? object_tangential : object_axial;
    return tangential ? environment_tangential : environment_axial;
  }
};

/// The plugin class for a rule given as a static descriptor and a Rule.
template <const PluginDescriptor& Descriptor, Rule kRule>
class RuleConstraint final : public MotionConstraint {
 public:
  static const PluginDescriptor& static_descriptor() { return Descriptor; }
  const PluginDescriptor& descriptor() const override { return Descriptor; }
  void classify(std::span<const CoordinateInfo> coordinates,
                std::span<std::uint8_t> window_constant) const override {
    for (std::size_t j = 0; j < coordinates.size(); ++j)
      window_constant[j] = kRule.constant(coordinates[j]) ? 1 : 0;
  }
};

using sdk::motion_descriptor;

}  // namespace contactid::motion
