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
  kNotImplemented = 7,   ///< a mode this version does not provide
};

}  // namespace contactid::app
