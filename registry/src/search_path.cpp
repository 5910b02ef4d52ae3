// Where plugins are looked for: caller's folders, then $CONTACTID_PLUGIN_PATH,
// then the folder next to the executable (see registry.hpp).
#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdlib>
#include <system_error>

#include "contactid/registry.hpp"
#include "registry_detail.hpp"

namespace contactid {

namespace fs = std::filesystem;

std::vector<fs::path> split_plugin_path(std::string_view value) {
  std::vector<fs::path> folders;
  while (!value.empty()) {
    const std::size_t colon = value.find(':');
    const std::string_view entry = value.substr(0, colon);
    // "a::b" and a trailing ':' are common slips when a path is built by
    // concatenation; an empty entry must not silently mean "current folder".
    if (!entry.empty()) folders.emplace_back(entry);
    if (colon == std::string_view::npos) break;
    value.remove_prefix(colon + 1);
  }
  return folders;
}

fs::path executable_plugin_dir() {
  std::error_code ec;
  const fs::path exe = boost::dll::program_location(ec);
  if (ec || exe.empty()) return {};
  // Same relative layout in the build tree (build/bin, build/lib/...) and in
  // an install prefix (bin, lib/...).
  return (exe.parent_path() / ".." / "lib" / "contactid" / "plugins").lexically_normal();
}

namespace {

// Absolute and normalised, so that messages show where the registry really
// looked even when the caller gave a relative folder.
fs::path absolute_folder(const fs::path& folder) {
  std::error_code ec;
  fs::path abs = fs::absolute(folder, ec);
  if (ec) abs = folder;
  abs = abs.lexically_normal();
  // "dir/" normalises to "dir/" (empty filename); drop the trailing separator.
  if (!abs.has_filename() && abs.has_parent_path() && abs != abs.root_path()) {
    abs = abs.parent_path();
  }
  return abs;
}

bool same_folder(const fs::path& a, const fs::path& b) {
  if (a == b) return true;
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

namespace detail {

std::vector<fs::path> normalise_search_path(const std::vector<fs::path>& candidates) {
  std::vector<fs::path> path;
  for (const fs::path& candidate : candidates) {
    if (candidate.empty()) continue;
    fs::path folder = absolute_folder(candidate);
    bool seen = false;
    for (const fs::path& earlier : path) seen = seen || same_folder(earlier, folder);
    if (!seen) path.push_back(std::move(folder));
  }
  return path;
}

}  // namespace detail

std::vector<fs::path> plugin_search_path(const std::vector<fs::path>& cli_dirs) {
  std::vector<fs::path> candidates = cli_dirs;
  if (const char* env = std::getenv(kPluginPathVariable)) {
    for (fs::path& dir : split_plugin_path(env)) candidates.push_back(std::move(dir));
  }
  if (fs::path exe_dir = executable_plugin_dir(); !exe_dir.empty()) {
    candidates.push_back(std::move(exe_dir));
  }
  return detail::normalise_search_path(candidates);
}

}  // namespace contactid
