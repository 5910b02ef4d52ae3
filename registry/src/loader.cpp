// Loading one candidate file and checking it, in the order of registry.hpp.
// Every failure becomes a refusal text; nothing the library does escapes.
#include <boost/dll/shared_library.hpp>
#include <exception>
#include <set>
#include <sstream>
#include <system_error>

#include "registry_detail.hpp"

namespace contactid::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kEntryAlias = "contactid_plugin_entry";

// Returns the first inconsistency of a list of C strings, or "".
std::string check_names(const char* what, const char* const* names, std::uint32_t count) {
  if (count == 0) return "";
  if (names == nullptr) {
    return std::string(what) + " count is " + std::to_string(count) + " but the array is null";
  }
  std::set<std::string_view> seen;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (names[i] == nullptr || names[i][0] == '\0') {
      return std::string(what) + " " + std::to_string(i) + " has no name";
    }
    if (!seen.insert(names[i]).second) {
      return std::string(what) + " '" + names[i] + "' is listed twice";
    }
  }
  return "";
}

std::string check_coordinates(const PluginDescriptor& d) {
  if (d.coordinate_count == 0) return "";
  if (d.coordinates == nullptr) {
    return "coordinate count is " + std::to_string(d.coordinate_count) + " but the array is null";
  }
  std::set<std::string_view> seen;
  for (std::uint32_t i = 0; i < d.coordinate_count; ++i) {
    const CoordinateInfo& c = d.coordinates[i];
    const std::string label = "coordinate " + std::to_string(i);
    if (c.name == nullptr || c.name[0] == '\0') return label + " has no name";
    if (!seen.insert(c.name).second)
      return "coordinate '" + std::string(c.name) + "' is listed twice";
    const auto side = static_cast<std::uint32_t>(c.side);
    const auto kind = static_cast<std::uint32_t>(c.kind);
    if (side > 1) return label + " '" + c.name + "' has side " + std::to_string(side) + " (0 or 1)";
    if (kind > 1) return label + " '" + c.name + "' has kind " + std::to_string(kind) + " (0 or 1)";
  }
  return "";
}

std::string check_exact_condition(const PluginDescriptor& d) {
  if (d.exact_residual_count == 0) {
    if (d.exact_parameter_count != 0)
      return "exact condition parameter count is " + std::to_string(d.exact_parameter_count) +
             " but its residual count is 0";
    return "";
  }
  if (d.exact_residual_count > kMaxExactResiduals)
    return "exact condition residual count is " + std::to_string(d.exact_residual_count) +
           " (at most " + std::to_string(kMaxExactResiduals) + ")";
  if (d.exact_parameter_count > kMaxExactParameters)
    return "exact condition parameter count is " + std::to_string(d.exact_parameter_count) +
           " (at most " + std::to_string(kMaxExactParameters) + ")";
  if (d.kind != PluginKind::contact_model) return "a motion constraint with an exact condition";
  return check_names("exact condition parameter", d.exact_parameters, d.exact_parameter_count);
}

// Check 5: everything the registry and the core will read later.
std::string check_entry(const PluginEntry& entry) {
  if (entry.descriptor == nullptr) return "inconsistent entry: the descriptor is null";
  const PluginDescriptor& d = *entry.descriptor;
  if (d.name == nullptr || d.name[0] == '\0')
    return "inconsistent entry: the descriptor has no name";
  const std::string named = "inconsistent entry of plugin '" + std::string(d.name) + "': ";
  const auto kind = static_cast<std::uint32_t>(d.kind);
  if (d.kind == PluginKind::contact_model) {
    if (entry.create_contact_model == nullptr) {
      return named + "a contact model without create_contact_model";
    }
    if (entry.create_motion_constraint != nullptr) {
      return named + "a contact model that also sets create_motion_constraint";
    }
  } else if (d.kind == PluginKind::motion_constraint) {
    if (entry.create_motion_constraint == nullptr) {
      return named + "a motion constraint without create_motion_constraint";
    }
    if (entry.create_contact_model != nullptr) {
      return named + "a motion constraint that also sets create_contact_model";
    }
  } else {
    return named + "kind " + std::to_string(kind) +
           " (expected 1 = contact model or 2 = motion constraint)";
  }
  for (const std::string& problem :
       {check_names("parameter", d.parameters, d.parameter_count), check_coordinates(d),
        check_names("derived quantity", d.derived, d.derived_count), check_exact_condition(d)}) {
    if (!problem.empty()) return named + problem;
  }
  return "";
}

PluginRecord make_record(const PluginEntry& entry, const fs::path& file) {
  const PluginDescriptor& d = *entry.descriptor;
  PluginRecord r{d.name,
                 d.kind,
                 d.description ? d.description : "",
                 {},
                 {},
                 {},
                 d.point_label ? d.point_label : "",
                 {},
                 0,
                 file,
                 entry.abi};
  for (std::uint32_t i = 0; i < d.parameter_count; ++i) r.parameters.emplace_back(d.parameters[i]);
  for (std::uint32_t i = 0; i < d.coordinate_count; ++i) {
    const CoordinateInfo& c = d.coordinates[i];
    r.coordinates.push_back(CoordinateRecord{c.name, c.side, c.kind});
  }
  for (std::uint32_t i = 0; i < d.derived_count; ++i) r.derived.emplace_back(d.derived[i]);
  if (d.exact_residual_count > 0) {
    for (std::uint32_t i = 0; i < d.exact_parameter_count; ++i)
      r.exact_parameters.emplace_back(d.exact_parameters[i]);
    r.exact_residuals = d.exact_residual_count;
  }
  return r;
}

LoadOutcome refuse(std::string reason) { return LoadOutcome{std::nullopt, std::move(reason)}; }

LoadOutcome load_checked(const fs::path& file) {
  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    // The throwing overload: its message carries dlerror's text (wrong ELF
    // class, missing dependency, undefined symbol...). RTLD_NOW makes an
    // unresolved symbol fail here rather than at some later call.
    library->load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::system_error& e) {
    return refuse(std::string("not a loadable library: ") + e.what());
  }

  if (!library->has(kEntryAlias)) {
    return refuse(std::string("no '") + kEntryAlias +
                  "' alias: not a contactid plugin, or built without "
                  "CONTACTID_EXPORT_CONTACT_MODEL / CONTACTID_EXPORT_MOTION_CONSTRAINT");
  }

  const PluginEntry* entry = nullptr;
  try {
    entry = library->get_alias<PluginEntryFunction>(kEntryAlias)();
  } catch (const std::exception& e) {
    return refuse(std::string("the entry function threw: ") + e.what());
  } catch (...) {
    return refuse("the entry function threw a non-standard exception");
  }
  if (entry == nullptr) return refuse("the entry function returned null");

  // Only AbiTag's layout is frozen: compare it before reading anything else.
  const AbiTag expected = current_abi_tag();
  if (!(entry->abi == expected)) {
    return refuse("ABI mismatch: " + describe_abi_mismatch(entry->abi, expected) +
                  "; rebuild the plugin against this contactid");
  }

  if (std::string problem = check_entry(*entry); !problem.empty()) return refuse(problem);
  return LoadOutcome{LoadedPlugin{make_record(*entry, file), std::move(library), entry}, ""};
}

}  // namespace

std::string describe_abi_mismatch(const AbiTag& found, const AbiTag& expected) {
  std::ostringstream out;
  const char* separator = "";
  auto field = [&](const char* label, std::uint32_t f, std::uint32_t e) {
    if (f == e) return;
    out << separator << label << ' ' << f << ", this build expects " << e;
    separator = "; ";
  };
  field("ABI version", found.abi_version, expected.abi_version);
  field("Eigen version", found.eigen_version, expected.eigen_version);
  field("EIGEN_MAX_ALIGN_BYTES", found.max_align_bytes, expected.max_align_bytes);
  field("compiler ABI (__GXX_ABI_VERSION)", found.compiler_abi, expected.compiler_abi);
  return out.str();
}

LoadOutcome load_plugin(const fs::path& file) {
  try {
    return load_checked(file);
  } catch (const std::exception& e) {
    // Reading a descriptor means calling into strings and arrays the plugin
    // owns; allocation failures and the like end up here, not in the caller.
    return refuse(std::string("unexpected failure while loading: ") + e.what());
  }
}

}  // namespace contactid::detail
