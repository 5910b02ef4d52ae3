"""contactid-report's command line: read the run's files, draw every figure,
write index.html; errors name the file, the line and the reason.
"""

import argparse
import pathlib
import sys

from .errors import EXIT_INTERNAL, EXIT_OK, EXIT_USAGE, ReportError

USAGE = """contactid-report --result RESULT.json --segmentation SEG.csv --input POSES.csv
                        [--input MORE.csv ...] --task TASK.yaml [--truth TRUTH.json]
                        --output DIR"""


def parse(argv):
    p = argparse.ArgumentParser(
        prog="contactid-report",
        usage=USAGE,
        description="Draws the paper's figures (segmentation, acceptance test, estimates over "
        "time, hole) from contactid-estimate's outputs, as PNG and SVG with the CSV of the data "
        "each draws, and an index.html that shows them all.",
        epilog="Exit codes: 0 ok, 2 usage, 3 bad input file, 4 bad task file, 1 internal error.",
    )
    p.add_argument("--result", required=True, metavar="RESULT.json")
    p.add_argument("--segmentation", required=True, metavar="SEG.csv")
    p.add_argument("--input", required=True, action="append", metavar="POSES.csv",
                   help="the estimator's inputs, in the same order")
    p.add_argument("--task", required=True, metavar="TASK.yaml")
    p.add_argument("--truth", metavar="TRUTH.json", help="the simulator's truth, drawn beside")
    p.add_argument("--output", required=True, metavar="DIR", help="folder to write (created)")
    return p.parse_args(argv)


def run(args):
    # Imported here so that --help works, and a missing matplotlib is reported
    # clearly, without the plotting stack.
    from . import acceptance_figure, estimates_figure, hole_figure, index_page
    from . import segmentation_figure
    from .inputs import load

    inputs = load(args)
    directory = pathlib.Path(args.output)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ReportError(directory, 0, f"cannot create the output folder: {e.strerror}")
    figures = [
        ("segmentation", segmentation_figure.draw(inputs, directory)),
        ("acceptance", acceptance_figure.draw(inputs, directory)),
        ("estimates", estimates_figure.draw(inputs, directory)),
        ("hole", hole_figure.draw(inputs, directory)),
    ]
    page = index_page.write(inputs, figures, directory)
    return directory / page


def main(argv=None):
    try:
        args = parse(sys.argv[1:] if argv is None else argv)
    except SystemExit as e:
        return EXIT_USAGE if e.code else EXIT_OK
    try:
        page = run(args)
    except ModuleNotFoundError as e:
        print(f"contactid-report: Python module '{e.name}' is missing; install Debian's "
              "python3-matplotlib and python3-yaml (scripts/deps.sh does)", file=sys.stderr)
        return EXIT_INTERNAL
    except ReportError as e:
        print(f"contactid-report: {e}", file=sys.stderr)
        return e.exit_code
    print(f"report: {page}")
    return EXIT_OK
