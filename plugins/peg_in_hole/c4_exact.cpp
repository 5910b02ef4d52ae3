// Contact 4 (paper eq. 8): the tip rim on the hole rim, a circle on a circle.
// Neither point is known from the pose, so there are no rows (describe()
// declines every pose: the two passes and the segmentation do not see this
// contact); the exact condition is all it has, which the refinement uses
// with exact_conditions. The tip rim crosses the surface plane z = h at two
// points; the arc between them that dips below h is inside the hole, so both
// crossings are at most R_h from the hole axis and the contact is where the
// farther one reaches it:
//     max over the crossings of their horizontal distance from (cx, cy) - R_h.
// Undefined where the tip rim does not cross z = h. With the peg's tilt
// plane through the hole axis both crossings touch (a two-point contact),
// where the max is not differentiable.
#include <Eigen/Core>
#include <cmath>

#include "exact_conditions.hpp"
#include "peg_geometry.hpp"

namespace contactid::peg {
namespace {

class C4Exact final : public PegContact<C4Exact, c4_exact> {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor("c4_exact",
                               "peg tip rim on the hole rim (exact condition only, no rows)")
            .exact_condition(kC4ExactParameters, 1);
    return d;
  }

  bool describe(const PoseView&, const ContactPointAffine&) const override { return false; }
};

}  // namespace
}  // namespace contactid::peg

CONTACTID_EXPORT_CONTACT_MODEL(contactid::peg::C4Exact)
