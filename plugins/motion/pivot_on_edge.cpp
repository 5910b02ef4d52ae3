// Paper 4.2, contact 2: "the peg slides, without rotating about its axis,
// across a fixed point on the rim": the point is fixed in the environment and
// describes a line of the object (its axial coordinate varies).
#include "motion_rule.hpp"

namespace contactid::motion {
constexpr PluginDescriptor kPivotOnEdge = motion_descriptor(
    "pivot_on_edge", "contact point fixed in the environment, sliding along a line of the object");
using PivotOnEdge = RuleConstraint<kPivotOnEdge, Rule{true, false, true, true}>;
}  // namespace contactid::motion

CONTACTID_EXPORT_MOTION_CONSTRAINT(contactid::motion::PivotOnEdge)
