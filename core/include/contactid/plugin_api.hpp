// The contract between the contactid core and its plugins.
//
// A plugin is a shared library that exports exactly one symbol, the Boost.DLL
// alias `contactid_plugin_entry` in the section `cid_plug`. It is a function
// returning a pointer to a static PluginEntry. The registry reads the entry's
// AbiTag first and refuses the library before touching anything else when the
// tag differs from its own, so every other type in this header may change
// between ABI versions; AbiTag and the position of PluginEntry::abi may not.
//
// Only plain data crosses the boundary (raw double buffers owned by the
// caller, C strings with static storage duration), as in Ceres'
// CostFunction::Evaluate: no Eigen objects, no std::function, no std::string.
//
// There are two kinds of plugin.
//
// * A contact model describes one point contact between the held object and
//   the environment. For a pose T_WG = [R p] of the tool frame G it states the
//   contact point twice, as affine functions of the unknowns:
//
//       q_g = c_g + B_g theta + sum_j G_j z_j      (in G; object-side coordinates)
//       q_w = c_w + B_w theta + sum_j G_j z_j      (in W; environment-side coordinates)
//
//   theta are the model's parameters (global properties such as
//   "peg_radius", named in the descriptor and shared by name between models),
//   z_j its contact coordinates, each on one side and of one kind. The core
//   closes the chain, R q_g + p = q_w, turns the coordinates that a motion
//   constraint declares window constants into unknowns and eliminates the
//   others by projecting onto the left null space of their directions. The
//   object side is written in G, not in the object frame, so that the grasp
//   offset (e.g. peg_length) is just another parameter column.
//
// * A motion constraint decides which contact coordinates are constant over
//   an estimation window and which vary freely with time (the paper's
//   "anticipated motions", section 3.1).
//
// Worked example, the fixed-point contact of a peg's tip rim on a plane
// (peg frame M = G shifted by L along z, surface z_w = h):
//
//     parameters  {"surface_height", "peg_length"}
//     coordinates {"u", object, tangential}, {"v", object, tangential},
//                 {"x", environment, tangential}, {"y", environment, tangential}
//     q_g = (0,0,0) + [0 e_z] theta + e_x u + e_y v        (L e_z + (u, v, 0))
//     q_w = (0,0,0) + [e_z 0] theta + e_x x + e_y y        ((x, y, h))
//
// With the motion constraint "fixed_in_object" (u, v constant, x, y free),
// the core finds one row per sample: a31 u + a32 v + a33 L + a34 = h.
//
// How to build, load and test a plugin, and the ABI rules in full (what a
// plugin may rely on, when kPluginAbiVersion changes): docs/writing-a-plugin.md.
#pragma once

#include <Eigen/Core>
#include <boost/dll/alias.hpp>
#include <cstdint>
#include <span>

namespace contactid {

/// Bumped whenever any type below changes layout or meaning: a field of a
/// struct added, removed or reordered, an enumerator's value, a virtual
/// function of ContactModel or MotionConstraint added, removed, reordered or
/// re-typed, the export macros, or a documented convention (frames, buffer
/// layouts and zeroing, what false or NaN means). Not for comments, nor for
/// new inline helpers in plugin_sdk.hpp, nor for anything inside the core.
/// There is no compatibility across versions: a bump means rebuilding every
/// plugin.
inline constexpr std::uint32_t kPluginAbiVersion = 2;

/// Identifies the build a plugin was compiled against. Layout frozen forever.
struct AbiTag {
  std::uint32_t abi_version;
  std::uint32_t eigen_version;    ///< world * 10000 + major * 100 + minor
  std::uint32_t max_align_bytes;  ///< EIGEN_MAX_ALIGN_BYTES
  std::uint32_t compiler_abi;     ///< __GXX_ABI_VERSION (0 where unknown)
};

/// The tag of the code being compiled: the plugin's own when used in a plugin
/// (the export macros store it in the entry), the registry's in the core.
constexpr AbiTag current_abi_tag() {
  return AbiTag{kPluginAbiVersion,
                EIGEN_WORLD_VERSION * 10000u + EIGEN_MAJOR_VERSION * 100u + EIGEN_MINOR_VERSION,
                static_cast<std::uint32_t>(EIGEN_MAX_ALIGN_BYTES),
#ifdef __GXX_ABI_VERSION
                static_cast<std::uint32_t>(__GXX_ABI_VERSION)
#else
                0u
#endif
  };
}

/// All four fields equal: the only condition under which a plugin is loaded.
constexpr bool operator==(const AbiTag& a, const AbiTag& b) {
  return a.abi_version == b.abi_version && a.eigen_version == b.eigen_version &&
         a.max_align_bytes == b.max_align_bytes && a.compiler_abi == b.compiler_abi;
}

/// What a plugin provides; PluginEntry has the matching factory set.
enum class PluginKind : std::uint32_t { contact_model = 1, motion_constraint = 2 };

/// Which body a contact coordinate lives on: the held object (expressed in G)
/// or the environment (expressed in W).
enum class Side : std::uint32_t { object = 0, environment = 1 };

/// Tangential coordinates move the point across a surface (the tip face, the
/// table top, around the hole wall); axial ones along an axis (the peg's side
/// generator, the hole's wall generator). Motion constraints are phrased in
/// these terms so that they apply to any contact model.
enum class CoordinateKind : std::uint32_t { tangential = 0, axial = 1 };

/// One contact coordinate z_j of a contact model. Motion constraints see only
/// side and kind; the name identifies it in results ("<contact>.<name>") and,
/// for "x" and "y" on the environment side, marks the point of point_label.
struct CoordinateInfo {
  const char* name;  ///< unique within the model; static storage duration
  Side side;
  CoordinateKind kind;
};

/// Static description, readable before any object is built. Every pointer
/// (strings and arrays) must stay valid while the library is loaded (static
/// storage duration); an array may be null only when its count is 0. A motion
/// constraint has no parameters, coordinates or derived quantities.
struct PluginDescriptor {
  /// Name in task files and --list-plugins; unique among the loaded plugins.
  const char* name;
  PluginKind kind;
  const char* description;  ///< one line
  /// Names of the parameters theta, in the order of the columns of B_g and
  /// B_w; shared by name with the other models of a task, and each must be
  /// declared in the task's parameters.
  const char* const* parameters;
  std::uint32_t parameter_count;
  /// The contact coordinates z_j, in the order of the columns G_j.
  const CoordinateInfo* coordinates;
  std::uint32_t coordinate_count;
  /// Quantities computed from parameters and window-constant coordinates
  /// (e.g. peg_radius = hypot(u, v)), see ContactModel::derive.
  const char* const* derived;
  std::uint32_t derived_count;
  /// When non-null, the environment-side coordinates named "x" and "y" (in W)
  /// of this contact, when they are window constants, are a point of the
  /// environment with this label (e.g. "rim"), which estimation passes collect
  /// (the circle fit through rim points).
  const char* point_label;
  /// The contact's exact condition (ContactModel::exact_residual), when the
  /// model has one: the global parameters it reads, by name and in the order
  /// of its `parameters` argument (they may differ from `parameters` above:
  /// an exact condition of a rim contact reads the hole circle itself), and
  /// how many scalar conditions it gives per pose (1 to
  /// kMaxExactResiduals; at most kMaxExactParameters parameters). Null and 0
  /// when the model has none.
  const char* const* exact_parameters;
  std::uint32_t exact_parameter_count;
  std::uint32_t exact_residual_count;
};

/// The most residuals an exact condition may give per pose, and the most
/// parameters it may read.
inline constexpr std::uint32_t kMaxExactResiduals = 3;
inline constexpr std::uint32_t kMaxExactParameters = 32;

/// One tool pose. rotation is R row-major (a11 a12 a13 a21 ...), position p.
/// Owned by the caller and valid only during the call it is passed to.
struct PoseView {
  double t;                ///< seconds
  const double* rotation;  ///< 9: R of T_WG, row-major, so rotation[6..8] = W's z seen from G
  const double* position;  ///< 3: p of T_WG, metres
};

/// Caller-owned buffers for ContactModel::describe; P = parameter_count,
/// K = coordinate_count. Matrices are column-major, 3 rows. Every entry is
/// zeroed by the caller before the call, so a plugin writes only non-zeros.
struct ContactPointAffine {
  double* object_offset;       ///< 3: c_g, in G
  double* object_parameters;   ///< 3 x P: B_g, in G
  double* env_offset;          ///< 3: c_w, in W
  double* env_parameters;      ///< 3 x P: B_w, in W
  double* coordinate_columns;  ///< 3 x K: G_j, in the frame of coordinate j's side
};

/// A contact model (see the top of this file). Objects are made by the
/// plugin's factory and destroyed by the host through the virtual destructor,
/// while the library stays loaded. The core may call describe() and derive()
/// any number of times, for any pose, in any order: keep no state between
/// calls, and let no exception escape (return false instead).
class ContactModel {
 public:
  virtual ~ContactModel();
  /// The same descriptor as the entry's (the export macros use
  /// static_descriptor() for both).
  virtual const PluginDescriptor& descriptor() const = 0;

  /// Fills `out` for this pose. Returns false where the model is undefined
  /// (e.g. the lowest rim point of an exactly upright peg); the core then
  /// drops the sample's rows for this model.
  virtual bool describe(const PoseView& pose, const ContactPointAffine& out) const = 0;

  /// values[i] = derived quantity i; jacobian (derived_count x (P + K),
  /// row-major) = its derivative by [parameters, coordinates]. Coordinates that
  /// are not window constants hold NaN. The default has no derived quantities.
  virtual void derive(std::span<const double> parameters, std::span<const double> coordinates,
                      std::span<double> values, std::span<double> jacobian) const;

  /// The contact's exact condition at this pose (DESIGN.md section 5): the
  /// incidence and tangency of the two surfaces with no per-window
  /// constants and no anticipated motion, as residuals in metres that vanish
  /// when the contact holds, e.g. for the hole rim on the peg's side
  /// min over the rim of (distance to the peg's axis) - r. `parameters` are
  /// the values of descriptor().exact_parameters; `residuals` has
  /// exact_residual_count entries. The refinement differentiates it
  /// numerically (central differences, in the parameters and in the pose), so
  /// it must be smooth near the contact and accurate to rounding: solve any
  /// inner extremum to convergence, not to a tolerance. Returns false where
  /// it is undefined at this pose. The default has no exact condition.
  virtual bool exact_residual(const PoseView& pose, std::span<const double> parameters,
                              std::span<double> residuals) const;
};

/// A motion constraint (an anticipated motion, paper section 3.1): which
/// contact coordinates of any contact model are window constants. Lifetime
/// and calling rules as for ContactModel.
class MotionConstraint {
 public:
  virtual ~MotionConstraint();
  /// The same descriptor as the entry's.
  virtual const PluginDescriptor& descriptor() const = 0;

  /// window_constant[j] = 1 when coordinate j keeps its value over a window
  /// under this anticipated motion, 0 when it varies freely. Decide from side
  /// and kind, not names, so that the rule applies to every contact model.
  /// window_constant arrives zeroed, one entry per coordinate.
  virtual void classify(std::span<const CoordinateInfo> coordinates,
                        std::span<std::uint8_t> window_constant) const = 0;
};

/// What the exported function returns. `abi` must stay the first member.
struct PluginEntry {
  AbiTag abi;                                       ///< current_abi_tag() of the plugin's build
  const PluginDescriptor* descriptor;               ///< static, never null
  ContactModel* (*create_contact_model)();          ///< set for contact models
  MotionConstraint* (*create_motion_constraint)();  ///< set for motion constraints
};

/// The type of the exported alias contactid_plugin_entry: returns a pointer
/// to a static PluginEntry; the registry calls it once per load.
using PluginEntryFunction = const PluginEntry*();

}  // namespace contactid

/// Exports a contact model class with a static `descriptor()` and a default
/// constructor. Use once per plugin library, at global scope.
#define CONTACTID_EXPORT_CONTACT_MODEL(ModelClass)                                 \
  namespace {                                                                      \
  const ::contactid::PluginEntry* contactid_plugin_entry_impl() {                  \
    static const ::contactid::PluginEntry entry{                                   \
        ::contactid::current_abi_tag(), &ModelClass::static_descriptor(),          \
        []() -> ::contactid::ContactModel* { return new ModelClass(); }, nullptr}; \
    return &entry;                                                                 \
  }                                                                                \
  }                                                                                \
  BOOST_DLL_ALIAS_SECTIONED(contactid_plugin_entry_impl, contactid_plugin_entry, cid_plug)

/// The same for a motion constraint class.
#define CONTACTID_EXPORT_MOTION_CONSTRAINT(ConstraintClass)                             \
  namespace {                                                                           \
  const ::contactid::PluginEntry* contactid_plugin_entry_impl() {                       \
    static const ::contactid::PluginEntry entry{                                        \
        ::contactid::current_abi_tag(), &ConstraintClass::static_descriptor(), nullptr, \
        []() -> ::contactid::MotionConstraint* { return new ConstraintClass(); }};      \
    return &entry;                                                                      \
  }                                                                                     \
  }                                                                                     \
  BOOST_DLL_ALIAS_SECTIONED(contactid_plugin_entry_impl, contactid_plugin_entry, cid_plug)
