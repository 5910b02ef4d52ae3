#include "contactid/errors.hpp"

namespace contactid {

std::string located_message(const std::string& file, std::size_t line, const std::string& reason) {
  if (line == 0) return file + ": " + reason;
  return file + ":" + std::to_string(line) + ": " + reason;
}

Error::~Error() = default;

InputError::InputError(std::string file, std::size_t line, std::string reason)
    : Error(located_message(file, line, reason)),
      file_(std::move(file)),
      line_(line),
      reason_(std::move(reason)) {}
InputError::~InputError() = default;

ConfigError::ConfigError(std::string file, std::size_t line, std::string reason)
    : Error(located_message(file, line, reason)),
      file_(std::move(file)),
      line_(line),
      reason_(std::move(reason)) {}
ConfigError::~ConfigError() = default;

PluginError::~PluginError() = default;
NotIdentifiable::~NotIdentifiable() = default;

}  // namespace contactid
