"""Matplotlib set-up shared by every figure: headless, reproducible, legible.

Agg draws without a display; SVG glyphs are written as paths (DejaVu Sans,
which Debian's python-matplotlib-data takes from fonts-dejavu-core) so a
figure looks the same in any viewer; a fixed hash salt and no date keep
re-runs byte-identical, so a report can be diffed.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

# Lengths are in metres in RESULT.json; millimetres read better at these scales.
MM_PER_M = 1000.0

# The colour of a state without contacts ("free"): the background, not an event.
NO_CONTACT_COLOUR = "#d9d9d9"
# States in task-file order take these (matplotlib's tab10 without its grey).
CONTACT_COLOURS = [
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#bcbd22",
    "#17becf",
]
UNCOVERED_COLOUR = "#ffffff"
DISAGREE_COLOUR = "#000000"
TRUTH_COLOUR = "#000000"
DPI = 110

plt.rcParams.update(
    {
        "font.family": "DejaVu Sans",
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "legend.fontsize": 9,
        "svg.fonttype": "path",
        "svg.hashsalt": "contactid-report",
        "axes.grid": True,
        "grid.alpha": 0.3,
    }
)


def state_colours(task):
    """state name -> colour, stable for a task network (its file order)."""
    colours, k = {}, 0
    for name, contacts in task.states:
        if contacts:
            colours[name] = CONTACT_COLOURS[k % len(CONTACT_COLOURS)]
            k += 1
        else:
            colours[name] = NO_CONTACT_COLOUR
    return colours


def save(fig, directory, stem):
    """Writes DIR/stem.png and DIR/stem.svg; returns their file names."""
    png, svg = f"{stem}.png", f"{stem}.svg"
    fig.savefig(directory / png, dpi=DPI, metadata={"Software": None})
    fig.savefig(directory / svg, metadata={"Date": None, "Creator": None})
    plt.close(fig)
    return png, svg
