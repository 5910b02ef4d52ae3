// Anchors the vtables and typeinfo of the plugin interfaces in one shared
// library, so that dynamic_cast and exceptions work across plugin DSOs.
#include "contactid/plugin_api.hpp"

namespace contactid {

ContactModel::~ContactModel() = default;
MotionConstraint::~MotionConstraint() = default;

void ContactModel::derive(std::span<const double>, std::span<const double>, std::span<double>,
                          std::span<double>) const {}

bool ContactModel::exact_residual(const PoseView&, std::span<const double>,
                                  std::span<double>) const {
  return false;
}

}  // namespace contactid
