// Deliberately broken contact models for the containment tests. Each is the
// c1_tangent model (tip rim on the surface at its lowest point, same
// parameters and coordinates, so it can replace c1_tangent in the example
// task) broken in exactly one way, chosen by one FAULT_* definition:
//
//   FAULT_THROWS          describe() throws, which the ABI forbids
//   FAULT_NAN             describe() writes NaN for the poses after t = 1 s
//   FAULT_EXTRA_COLUMN    describe() fills 4 parameter columns; it declares 3
//   FAULT_EXTRA_ROW       describe() writes its coordinate columns as 4-row
//                         columns (8 doubles where the buffer holds 6)
//   FAULT_MISSING_SYMBOL  calls a function no library defines, so loading
//                         (RTLD_NOW) fails
//   FAULT_WRONG_ABI       its entry carries the next ABI version
//
// The entry is hand-written instead of using CONTACTID_EXPORT_CONTACT_MODEL,
// which would not let us get the ABI tag wrong.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "contactid/plugin_sdk.hpp"

#ifdef FAULT_MISSING_SYMBOL
// Declared, never defined anywhere: the dynamic loader cannot resolve it.
extern "C" double contactid_faulty_plugin_undefined_function(double);
#endif

namespace {

using namespace contactid;

const char* const kParameters[] = {"peg_radius", "peg_length", "surface_height"};
const CoordinateInfo kCoordinates[] = {{"x", Side::environment, CoordinateKind::tangential},
                                       {"y", Side::environment, CoordinateKind::tangential}};

class FaultyC1 final : public ContactModel {
 public:
  static const PluginDescriptor& static_descriptor() {
    static const PluginDescriptor d =
        sdk::ContactDescriptor(FAULTY_NAME, "deliberately broken c1_tangent (test fixture)")
            .parameters(kParameters)
            .coordinates(kCoordinates);
    return d;
  }
  const PluginDescriptor& descriptor() const override { return static_descriptor(); }

  bool describe(const PoseView& pose, const ContactPointAffine& out) const override {
    const double a31 = pose.rotation[6], a32 = pose.rotation[7];
    const double s = std::hypot(a31, a32);
    if (!(s > 1e-9)) return false;
#ifdef FAULT_THROWS
    throw std::runtime_error("faulty plugin: describe() gives up");
#endif
    sdk::AffineViews v(out, 3, 2);
    v.object_parameters.col(0) = Eigen::Vector3d(-a31 / s, -a32 / s, 0.0);
    v.object_parameters.col(1) = Eigen::Vector3d::UnitZ();
    v.env_parameters.col(2) = Eigen::Vector3d::UnitZ();
    v.coordinate_columns.col(0) = Eigen::Vector3d::UnitX();
    v.coordinate_columns.col(1) = Eigen::Vector3d::UnitY();
#ifdef FAULT_NAN
    if (pose.t > 1.0) v.env_parameters(2, 2) = std::numeric_limits<double>::quiet_NaN();
#endif
#ifdef FAULT_EXTRA_COLUMN
    sdk::AffineViews wide(out, 4, 2);
    wide.object_parameters.col(3) = Eigen::Vector3d::UnitZ();
#endif
#ifdef FAULT_EXTRA_ROW
    for (int i = 0; i < 4 * 2; ++i) out.coordinate_columns[i] = i % 5 == 0 ? 1.0 : 0.5;
#endif
#ifdef FAULT_MISSING_SYMBOL
    v.object_offset.x() = contactid_faulty_plugin_undefined_function(pose.t);
#endif
    return true;
  }
};

const PluginEntry* faulty_entry() {
  AbiTag abi = current_abi_tag();
#ifdef FAULT_WRONG_ABI
  abi.abi_version = kPluginAbiVersion + 1;
#endif
  static const PluginEntry entry{abi, &FaultyC1::static_descriptor(),
                                 []() -> ContactModel* { return new FaultyC1(); }, nullptr};
  return &entry;
}

}  // namespace

BOOST_DLL_ALIAS_SECTIONED(faulty_entry, contactid_plugin_entry, cid_plug)
