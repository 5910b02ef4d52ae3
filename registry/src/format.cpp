// The human-readable listing behind `contactid-estimate --list-plugins`.
#include <algorithm>
#include <sstream>

#include "contactid/registry.hpp"

namespace contactid {

namespace {

const char* to_string(Side side) { return side == Side::object ? "object" : "environment"; }
const char* to_string(CoordinateKind kind) {
  return kind == CoordinateKind::tangential ? "tangential" : "axial";
}

template <class Items, class Format>
std::string comma_list(const Items& items, Format format) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + format(item);
  return out.empty() ? "(none)" : out;
}

}  // namespace

std::string format_plugin_list(const Registry& registry) {
  std::ostringstream out;
  const auto& missing = registry.missing_folders();
  out << "search path:\n";
  for (const auto& folder : registry.search_path()) {
    const bool absent = std::find(missing.begin(), missing.end(), folder) != missing.end();
    out << "  " << folder.string() << (absent ? "  (missing)" : "") << '\n';
  }

  out << "plugins:" << (registry.plugins().empty() ? " (none)" : "") << '\n';
  for (const PluginRecord& p : registry.plugins()) {
    out << "  " << p.name << "  [" << contactid::to_string(p.kind) << "]  " << p.path.string()
        << '\n';
    if (!p.description.empty()) out << "      " << p.description << '\n';
    if (p.kind == PluginKind::contact_model) {
      out << "      parameters: " << comma_list(p.parameters, [](const auto& s) { return s; })
          << '\n';
      out << "      coordinates: " << comma_list(p.coordinates, [](const CoordinateRecord& c) {
        return c.name + " (" + to_string(c.side) + ", " + to_string(c.kind) + ")";
      }) << '\n';
      if (!p.derived.empty()) {
        out << "      derived: " << comma_list(p.derived, [](const auto& s) { return s; }) << '\n';
      }
      if (!p.point_label.empty()) out << "      point label: " << p.point_label << '\n';
      if (p.exact_residuals > 0)
        out << "      exact condition: " << p.exact_residuals << " residual"
            << (p.exact_residuals == 1 ? "" : "s") << " in "
            << comma_list(p.exact_parameters, [](const auto& s) { return s; }) << '\n';
    }
  }

  out << "refused:" << (registry.refused().empty() ? " (none)" : "") << '\n';
  for (const RefusedPlugin& r : registry.refused()) {
    out << "  " << r.path.string() << ": " << r.reason << '\n';
  }
  return out.str();
}

}  // namespace contactid
