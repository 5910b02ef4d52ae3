// Exception types of contactid. Each carries enough context to be printed as
// is ("file:line: reason"); the apps map each type to a distinct exit code.
// Destructors are out of line (core/src/errors.cpp) so that the typeinfo has
// one home and `catch` works across shared libraries built with hidden
// visibility.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace contactid {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

/// Bad pose data: malformed file, NaN, non-unit quaternion, time going back.
class InputError : public Error {
 public:
  InputError(std::string file, std::size_t line, std::string reason);
  ~InputError() override;
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }  ///< 1-based; 0 when not tied to a line
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

/// Bad task configuration (unknown key, unknown plugin, inconsistent network).
class ConfigError : public Error {
 public:
  ConfigError(std::string file, std::size_t line, std::string reason);
  ~ConfigError() override;
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

/// A plugin could not be found, loaded or used.
class PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};

/// The data do not determine the requested unknowns.
class NotIdentifiable : public Error {
 public:
  using Error::Error;
  ~NotIdentifiable() override;
};

/// "file:line: reason", or "file: reason" when line is 0.
std::string located_message(const std::string& file, std::size_t line, const std::string& reason);

}  // namespace contactid
