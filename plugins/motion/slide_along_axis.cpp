// Paper 4.2, contact 3: "the peg slides, without rotating about its axis,
// along the interior of the hole, parallel to its axis": the point is fixed
// on the object and describes a line of the environment.
#include "motion_rule.hpp"

namespace contactid::motion {
constexpr PluginDescriptor kSlideAlongAxis = motion_descriptor(
    "slide_along_axis", "contact point fixed on the object, sliding along an environment axis");
using SlideAlongAxis = RuleConstraint<kSlideAlongAxis, Rule{true, true, true, false}>;
}  // namespace contactid::motion

CONTACTID_EXPORT_MOTION_CONSTRAINT(contactid::motion::SlideAlongAxis)
