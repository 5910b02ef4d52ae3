// Exit codes of the contactid apps (documented in README.md).
#pragma once

namespace contactid::app {

enum ExitCode : int {
  kOk = 0,
  kInternalError = 1,
  kUsageError = 2,       ///< bad command line
  kInputError = 3,       ///< bad pose data
  kConfigError = 4,      ///< bad task configuration
  kNotIdentifiable = 5,  ///< the data determine none of the requested parameters
  kPluginError = 6,      ///< a plugin could not be found, loaded or used
  /// Reserved for a mode a version does not provide; this one exits with 4
  /// for a combination the task config asks for that is not built (its
  /// message says which), so nothing returns 7 now.
  kNotImplemented = 7,
};

}  // namespace contactid::app
