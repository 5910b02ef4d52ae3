// Which files of a folder are plugin candidates.
#include <algorithm>
#include <boost/dll/shared_library.hpp>
#include <system_error>

#include "registry_detail.hpp"

namespace contactid::detail {

namespace fs = std::filesystem;

namespace {

// The prefix keeps the registry from dlopen-ing unrelated libraries that
// happen to share a folder (e.g. an install's lib/), which would run their
// static initialisers.
constexpr std::string_view kPrefix = "contactid_plugin_";

bool is_candidate_name(const std::string& name, const std::string& suffix) {
  return name.size() > kPrefix.size() + suffix.size() && name.starts_with(kPrefix) &&
         name.ends_with(suffix);
}

}  // namespace

std::optional<std::vector<fs::path>> discover_plugins(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return std::nullopt;
  fs::directory_iterator it(folder, ec);
  if (ec) return std::nullopt;

  const std::string suffix = boost::dll::shared_library::suffix().string();
  std::vector<fs::path> files;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::path& file = it->path();
    std::error_code type_ec;
    // is_regular_file follows symlinks, so a link to a plugin counts too.
    if (is_candidate_name(file.filename().string(), suffix) && fs::is_regular_file(file, type_ec)) {
      files.push_back(file);
    }
  }
  // Directory order is the file system's whim; sorting makes "first found
  // wins" reproducible.
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return files;
}

}  // namespace contactid::detail
