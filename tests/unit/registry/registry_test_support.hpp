// Shared by the registry tests: fixture folders and an environment guard.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "contactid/registry.hpp"

namespace contactid::test {

inline const std::filesystem::path kGoodDir = FIXTURE_GOOD_DIR;
inline const std::filesystem::path kBadDir = FIXTURE_BAD_DIR;
inline const std::filesystem::path kDupDir = FIXTURE_DUP_DIR;

/// Sets (or unsets, for nullopt) an environment variable for one scope and
/// restores the previous state afterwards.
class EnvGuard {
 public:
  EnvGuard(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~EnvGuard() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

inline const RefusedPlugin* find_refused(const Registry& registry,
                                         const std::filesystem::path& file) {
  for (const RefusedPlugin& refused : registry.refused()) {
    if (refused.path == file) return &refused;
  }
  return nullptr;
}

inline std::filesystem::path plugin_file(const std::filesystem::path& dir, const std::string& n) {
  return dir / ("contactid_plugin_" + n + ".so");
}

}  // namespace contactid::test
