"""The report's errors: each names the file, the line when one applies, and why."""

# Exit codes shared with contactid-estimate (apps/estimate/include/contactid/app/exit_codes.hpp).
EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_INPUT = 3
EXIT_CONFIG = 4


class ReportError(Exception):
    """A file the report reads is missing or malformed."""

    def __init__(self, path, line, reason, exit_code=EXIT_INPUT):
        self.path = str(path)
        self.line = line
        self.reason = reason
        self.exit_code = exit_code
        where = f"{self.path}:{line}" if line else self.path
        super().__init__(f"{where}: {reason}")
