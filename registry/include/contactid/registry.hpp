// The plugin registry: finds contactid plugins on disk, checks them, and builds
// their objects. The core knows no plugin; everything it uses at run time
// comes through here.
//
// Search path (fixed order, first folder wins on duplicate names):
//   1. the folders given by the caller (the apps' --plugins options),
//   2. the folders in $CONTACTID_PLUGIN_PATH (colon-separated; empty entries
//      are ignored),
//   3. <exe_dir>/../lib/contactid/plugins, where exe_dir is the folder of the
//      running executable; build tree and install tree share this layout, so
//      the apps find the project's own plugins without any flag.
// A folder that appears twice is searched once, at its first position.
//
// Discovery: in each folder, non-recursively and sorted by file name so that
// the result does not depend on the file system's order, every regular file
// named contactid_plugin_*<shared_library::suffix()> (".so" on Linux).
//
// Each candidate is loaded and checked in this order; the first failure
// refuses the file with a reason naming it, and the scan goes on:
//   1. the file is a loadable library (the dlerror text is kept),
//   2. it exports the Boost.DLL alias `contactid_plugin_entry`,
//   3. calling it returns a non-null entry without throwing,
//   4. the entry's AbiTag equals current_abi_tag() (read before anything else
//      of the entry, since every other type may differ across ABI versions),
//   5. the descriptor is consistent (non-null name, kind 1 or 2, the matching
//      factory set, non-null arrays and names for non-zero counts),
//   6. no plugin of the same name was loaded from an earlier file (the reason
//      names both files).
// Nothing a plugin does during loading escapes as an exception.
//
// Lifetime: every object handed out is a std::shared_ptr whose deleter owns a
// reference to its library, so the code behind its vtable stays mapped for as
// long as the object lives, even after the Registry is gone. The Registry
// itself may be copied and moved; copies share the loaded libraries.
//
// Worked example (the estimator's start-up):
//
//   contactid::Registry registry(cli_plugin_dirs);          // scans, never throws
//   if (list_plugins) std::cout << contactid::format_plugin_list(registry);
//   for (const auto& refused : registry.refused())
//     std::cerr << "warning: " << refused.path.string() << ": " << refused.reason << "\n";
//   std::shared_ptr<contactid::ContactModel> c1 =
//       registry.create_contact_model("c1");                // throws PluginError if unknown
//   std::shared_ptr<contactid::MotionConstraint> fixed =
//       registry.create_motion_constraint("fixed_in_object");
//   const contactid::PluginRecord* rec = registry.find("c1");  // metadata, no object
//   // rec->parameters, rec->coordinates ... are usable without building anything.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "contactid/errors.hpp"
#include "contactid/plugin_api.hpp"

namespace boost::dll {
class shared_library;
}

namespace contactid {

/// Name of the environment variable holding extra plugin folders.
inline constexpr const char* kPluginPathVariable = "CONTACTID_PLUGIN_PATH";

/// Owned copy of a CoordinateInfo.
struct CoordinateRecord {
  std::string name;
  Side side;
  CoordinateKind kind;
};

/// Everything the registry knows about one loaded plugin, copied out of its
/// descriptor (so it never dangles) plus where it came from.
struct PluginRecord {
  std::string name;
  PluginKind kind;
  std::string description;
  std::vector<std::string> parameters;
  std::vector<CoordinateRecord> coordinates;
  std::vector<std::string> derived;
  std::string point_label;  ///< empty when the descriptor's point_label is null
  /// The exact condition's parameters and residual count (0: none).
  std::vector<std::string> exact_parameters;
  std::uint32_t exact_residuals = 0;
  std::filesystem::path path;
  AbiTag abi;
};

/// A candidate file that was not loaded, and why.
struct RefusedPlugin {
  std::filesystem::path path;
  std::string reason;
};

/// "contact model" / "motion constraint" / "unknown kind N".
std::string to_string(PluginKind kind);

/// Splits a CONTACTID_PLUGIN_PATH value at ':' and drops empty entries.
std::vector<std::filesystem::path> split_plugin_path(std::string_view value);

/// <exe_dir>/../lib/contactid/plugins, lexically normalised.
std::filesystem::path executable_plugin_dir();

/// The full search path in its fixed order: cli_dirs, then the folders in
/// $CONTACTID_PLUGIN_PATH, then executable_plugin_dir(); later repetitions of
/// a folder are dropped.
std::vector<std::filesystem::path> plugin_search_path(
    const std::vector<std::filesystem::path>& cli_dirs);

class Registry {
 public:
  /// Scans plugin_search_path(cli_dirs). Never throws for bad plugins; see
  /// refused().
  explicit Registry(const std::vector<std::filesystem::path>& cli_dirs = {});

  /// Scans exactly `folders` (made absolute, repeats dropped), in order,
  /// ignoring the environment and the executable's location: for tools and
  /// tests that need a closed world.
  static Registry with_search_path(std::vector<std::filesystem::path> folders);

  /// The loaded plugin called `name`, or nullptr.
  const PluginRecord* find(const std::string& name) const;

  /// Loaded plugins in discovery order.
  const std::vector<PluginRecord>& plugins() const { return records_; }
  const std::vector<RefusedPlugin>& refused() const { return refused_; }
  const std::vector<std::filesystem::path>& search_path() const { return search_path_; }
  /// Folders of search_path() that did not exist (or were not folders) when scanned.
  const std::vector<std::filesystem::path>& missing_folders() const { return missing_; }

  /// A new object of the contact model `name`; it keeps its library loaded.
  /// \throw PluginError when no contact model has that name (the message lists
  ///        the known ones and the search path), when `name` is a motion
  ///        constraint, or when the plugin's factory fails.
  std::shared_ptr<ContactModel> create_contact_model(const std::string& name) const;

  /// The same for motion constraints.
  std::shared_ptr<MotionConstraint> create_motion_constraint(const std::string& name) const;

 private:
  struct Loaded;  // library handle + entry, parallel to records_

  struct Unscanned {};
  explicit Registry(Unscanned) {}
  void scan(std::vector<std::filesystem::path> folders);
  void consider(const std::filesystem::path& file);
  const Loaded& lookup(const std::string& name, PluginKind wanted) const;

  std::vector<std::filesystem::path> search_path_;
  std::vector<std::filesystem::path> missing_;
  std::vector<PluginRecord> records_;
  std::vector<std::shared_ptr<const Loaded>> loaded_;
  std::vector<RefusedPlugin> refused_;
};

/// The text of `contactid-estimate --list-plugins`: the search path (missing
/// folders marked), each plugin (name, kind, path, parameters, description),
/// then the refused files with their reasons.
std::string format_plugin_list(const Registry& registry);

}  // namespace contactid
