#!/usr/bin/python3
"""contactid-report: the paper's figures from contactid-estimate's outputs.

Debian's own interpreter, not whatever python3 is first on PATH: the plotting
library comes from Debian's python3-matplotlib, which only it can import.
The package contactid_report/ lies beside this file in the source tree, and
in <prefix>/share/contactid/report beside <prefix>/bin in a build or install.
"""

import pathlib
import sys

# No __pycache__ beside the modules: run from the source tree, it would litter it.
sys.dont_write_bytecode = True

HERE = pathlib.Path(__file__).resolve().parent
for candidate in (HERE, HERE.parent / "share" / "contactid" / "report"):
    if (candidate / "contactid_report" / "cli.py").is_file():
        sys.path.insert(0, str(candidate))
        break

from contactid_report.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
