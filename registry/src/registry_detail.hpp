// Internals of the registry, shared by its source files; not installed.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contactid/registry.hpp"

namespace boost::dll {
class shared_library;
}

namespace contactid::detail {

/// Absolute, normalised folders; empty entries and repetitions of an earlier
/// folder (also through symlinks) dropped.
std::vector<std::filesystem::path> normalise_search_path(
    const std::vector<std::filesystem::path>& candidates);

/// The plugin candidates in `folder`, sorted by file name; nullopt when the
/// folder does not exist or cannot be read.
std::optional<std::vector<std::filesystem::path>> discover_plugins(
    const std::filesystem::path& folder);

/// A library that passed every check, with its entry.
struct LoadedPlugin {
  PluginRecord record;
  std::shared_ptr<boost::dll::shared_library> library;
  const PluginEntry* entry;
};

/// Either a loaded plugin or the reason it was refused (checks 1-5 of
/// registry.hpp; duplicates are the caller's business). Never throws for
/// anything the library does.
struct LoadOutcome {
  std::optional<LoadedPlugin> plugin;
  std::string refusal;
};
LoadOutcome load_plugin(const std::filesystem::path& file);

/// "ABI version 999, this build expects 1; ..." for each differing field.
std::string describe_abi_mismatch(const AbiTag& found, const AbiTag& expected);

}  // namespace contactid::detail
