// Paper 4.2, contact 1: "the peg slides on a plane without rotating about its
// axis": the contact point is fixed on the object and moves freely over the
// environment.
#include "motion_rule.hpp"

namespace contactid::motion {
constexpr PluginDescriptor kFixedInObject = motion_descriptor(
    "fixed_in_object", "contact point fixed on the object, free on the environment");
using FixedInObject = RuleConstraint<kFixedInObject, Rule{true, true, false, false}>;
}  // namespace contactid::motion

CONTACTID_EXPORT_MOTION_CONSTRAINT(contactid::motion::FixedInObject)
