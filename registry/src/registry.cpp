// Scanning the search path, and creating objects that keep their library.
#include <boost/dll/shared_library.hpp>
#include <exception>

#include "registry_detail.hpp"

namespace contactid {

namespace fs = std::filesystem;

struct Registry::Loaded {
  std::shared_ptr<boost::dll::shared_library> library;
  const PluginEntry* entry;
};

namespace {

// Owns a reference to the library so that the object's vtable and
// destructor stay mapped until the object is gone (STYLE.md pattern 6).
template <class T>
struct LibraryDeleter {
  std::shared_ptr<boost::dll::shared_library> library;
  void operator()(T* object) {
    delete object;
    // Release now rather than when the control block dies: a weak_ptr to the
    // object must not pin the library.
    library.reset();
  }
};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out.empty() ? "(none)" : out;
}

std::string join(const std::vector<fs::path>& items) {
  std::vector<std::string> strings;
  for (const fs::path& item : items) strings.push_back(item.string());
  return join(strings);
}

std::string located(const PluginRecord& record) {
  return "plugin '" + record.name + "' (" + record.path.string() + ")";
}

template <class T>
std::shared_ptr<T> call_factory(T* (*factory)(), const PluginRecord& record,
                                const std::shared_ptr<boost::dll::shared_library>& library) {
  T* raw = nullptr;
  try {
    raw = factory();
  } catch (const std::exception& e) {
    throw PluginError(located(record) + ": the factory threw: " + e.what());
  } catch (...) {
    throw PluginError(located(record) + ": the factory threw a non-standard exception");
  }
  if (raw == nullptr) throw PluginError(located(record) + ": the factory returned null");
  return std::shared_ptr<T>(raw, LibraryDeleter<T>{library});
}

}  // namespace

std::string to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::contact_model:
      return "contact model";
    case PluginKind::motion_constraint:
      return "motion constraint";
  }
  return "unknown kind " + std::to_string(static_cast<std::uint32_t>(kind));
}

Registry::Registry(const std::vector<fs::path>& cli_dirs) { scan(plugin_search_path(cli_dirs)); }

Registry Registry::with_search_path(std::vector<fs::path> folders) {
  Registry registry{Unscanned{}};
  registry.scan(detail::normalise_search_path(folders));
  return registry;
}

void Registry::scan(std::vector<fs::path> folders) {
  search_path_ = std::move(folders);
  for (const fs::path& folder : search_path_) {
    const auto files = detail::discover_plugins(folder);
    if (!files) {
      missing_.push_back(folder);
      continue;
    }
    for (const fs::path& file : *files) consider(file);
  }
}

void Registry::consider(const fs::path& file) {
  detail::LoadOutcome outcome = detail::load_plugin(file);
  if (!outcome.plugin) {
    refused_.push_back(RefusedPlugin{file, std::move(outcome.refusal)});
    return;
  }
  detail::LoadedPlugin& plugin = *outcome.plugin;
  if (const PluginRecord* first = find(plugin.record.name)) {
    // Naming both files is what makes a stale copy on the path findable.
    refused_.push_back(RefusedPlugin{file, "duplicate plugin name '" + plugin.record.name +
                                               "': already loaded from " + first->path.string() +
                                               " (the first one found wins)"});
    return;
  }
  records_.push_back(std::move(plugin.record));
  loaded_.push_back(
      std::make_shared<const Loaded>(Loaded{std::move(plugin.library), plugin.entry}));
}

const PluginRecord* Registry::find(const std::string& name) const {
  for (const PluginRecord& record : records_) {
    if (record.name == name) return &record;
  }
  return nullptr;
}

const Registry::Loaded& Registry::lookup(const std::string& name, PluginKind wanted) const {
  for (std::size_t i = 0; i < records_.size(); ++i) {
    if (records_[i].name != name) continue;
    if (records_[i].kind != wanted) {
      throw PluginError("plugin '" + name + "' is a " + to_string(records_[i].kind) + " (" +
                        records_[i].path.string() + "), not a " + to_string(wanted));
    }
    return *loaded_[i];
  }
  std::vector<std::string> known;
  for (const PluginRecord& record : records_) {
    if (record.kind == wanted) known.push_back(record.name);
  }
  std::string message = "no " + to_string(wanted) + " plugin '" + name +
                        "'; known: " + join(known) + " (searched: " + join(search_path_) + ")";
  // The usual reason a plugin "is not there" is that it was refused: say so.
  const std::string expected_file =
      "contactid_plugin_" + name + boost::dll::shared_library::suffix().string();
  for (const RefusedPlugin& refused : refused_) {
    if (refused.path.filename() == expected_file) {
      message += "; note: " + refused.path.string() + " was refused: " + refused.reason;
    }
  }
  throw PluginError(message);
}

std::shared_ptr<ContactModel> Registry::create_contact_model(const std::string& name) const {
  const Loaded& loaded = lookup(name, PluginKind::contact_model);
  return call_factory(loaded.entry->create_contact_model, *find(name), loaded.library);
}

std::shared_ptr<MotionConstraint> Registry::create_motion_constraint(
    const std::string& name) const {
  const Loaded& loaded = lookup(name, PluginKind::motion_constraint);
  return call_factory(loaded.entry->create_motion_constraint, *find(name), loaded.library);
}

}  // namespace contactid
