"""The hole (paper Figs. 7 and 11): the rim points in the horizontal plane with
their +-2 std, the fitted circle, its centre with the 95% confidence ellipse,
and the truth circle when the truth is known.
"""

import math

import matplotlib.pyplot as plt
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Ellipse, Patch
from matplotlib.ticker import MaxNLocator

from .csv_out import write_csv
from .style import MM_PER_M, TRUTH_COLOUR, save, state_colours

# chi-square with 2 degrees of freedom at 95%: the ellipse {d' C^-1 d <= k}.
CHI2_2DOF_95 = 5.991464547107979
FIT_COLOUR = "#000000"
ELLIPSE_COLOUR = "#9ecae1"
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]


def _mm(v):
    return float(v) * MM_PER_M if v is not None else math.nan


def collect(inputs):
    result, rows = inputs.result, []
    for p in result.get("rim_point_sources") or []:
        std = p.get("std") or [None, None]
        rows.append(["rim_point", p.get("input"), p.get("state"), p.get("contact"),
                     p.get("segment"), _mm(p["point"][0]), _mm(p["point"][1]), _mm(std[0]),
                     _mm(std[1]), None, None])
    fit = result.get("circle_fit")
    if fit:
        cs = fit.get("center_std") or [None, None]
        semi = [math.sqrt(CHI2_2DOF_95) * _mm(s) for s in cs]
        rows.append(["fitted_circle", None, None, None, None, _mm(fit["center"][0]),
                     _mm(fit["center"][1]), _mm(cs[0]), _mm(cs[1]), _mm(fit["radius"]),
                     _mm(fit.get("radius_std"))])
        rows.append(["centre_ellipse_95", None, None, None, None, _mm(fit["center"][0]),
                     _mm(fit["center"][1]), semi[0], semi[1], None, None])
    names = inputs.task.circle_fit or {}
    truth = inputs.truth or {}
    if all(names.get(k) in truth for k in ("center_x", "center_y", "radius")):
        rows.append(["truth_circle", None, None, None, None, _mm(truth[names["center_x"]]),
                     _mm(truth[names["center_y"]]), None, None, _mm(truth[names["radius"]]), None])
    return rows


HEADER = ["kind", "input", "state", "contact", "segment", "x_mm", "y_mm", "x_std_mm", "y_std_mm",
          "radius_mm", "radius_std_mm"]


def _circle(ax, row, **style):
    ax.add_patch(Circle((row[5], row[6]), row[9], fill=False, **style))


def _rim_points(ax, points, task, colours):
    """Marker by contact, colour by state; earlier states of the task drawn larger
    and hollow, so that two states' estimates of the same rim point both show."""
    order = [name for name, _ in task.states]
    contacts = sorted({r[3] for r in points if r[3] is not None})
    seen = set()
    for r in sorted(points, key=lambda r: order.index(r[2]) if r[2] in order else 0):
        rank = order.index(r[2]) if r[2] in order else 0
        size = max(5.0, 13.0 - 2.5 * rank)
        marker = MARKERS[contacts.index(r[3]) % len(MARKERS)] if r[3] in contacts else "o"
        key = (r[2], r[3])
        label = f"rim point: state {r[2]}, contact {r[3]}" if key not in seen else None
        seen.add(key)
        colour = colours.get(r[2], "#444444")
        ax.errorbar(r[5], r[6], xerr=2 * r[7], yerr=2 * r[8], fmt=marker, ms=size, mfc="none",
                    mec=colour, mew=2.0, ecolor=colour, elinewidth=1.2, capsize=3, label=label)


def draw(inputs, directory):
    rows = collect(inputs)
    colours = state_colours(inputs.task)
    fig = plt.figure(figsize=(12, 7.6))
    grid = fig.add_gridspec(2, 2, width_ratios=[2.1, 1], height_ratios=[1, 1], wspace=0.25,
                            hspace=0.3)
    ax = fig.add_subplot(grid[:, 0])
    zoom = fig.add_subplot(grid[0, 1])
    legend_ax = fig.add_subplot(grid[1, 1])
    legend_ax.axis("off")
    points = [r for r in rows if r[0] == "rim_point"]
    fit = next((r for r in rows if r[0] == "fitted_circle"), None)
    ellipse = next((r for r in rows if r[0] == "centre_ellipse_95"), None)
    truth = next((r for r in rows if r[0] == "truth_circle"), None)
    _rim_points(ax, points, inputs.task, colours)
    handles = []
    if fit:
        _circle(ax, fit, color=FIT_COLOUR, lw=1.6)
        ax.plot(fit[5], fit[6], "x", color=FIT_COLOUR, ms=9, mew=1.5)
        handles.append(Line2D([], [], color=FIT_COLOUR, marker="x",
                              label=f"fitted circle: r = {fit[9]:.4f} +- {fit[10]:.4f} mm,\n"
                              f"centre ({fit[5]:.4f}, {fit[6]:.4f}) mm"))
    if truth:
        _circle(ax, truth, color=TRUTH_COLOUR, ls="--", lw=1.3)
        ax.plot(truth[5], truth[6], "+", color=TRUTH_COLOUR, ms=12, mew=1.5)
        handles.append(Line2D([], [], color=TRUTH_COLOUR, ls="--", marker="+", ms=10,
                              label=f"truth: r = {truth[9]:.4f} mm,\n"
                              f"centre ({truth[5]:.4f}, {truth[6]:.4f}) mm"))
    if ellipse:
        _zoom(zoom, fit, ellipse, truth)
        handles.append(Patch(facecolor=ELLIPSE_COLOUR, edgecolor=FIT_COLOUR,
                             label="95% confidence ellipse of the centre"))
    else:
        zoom.axis("off")
    _frame(ax, rows)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [mm] (world frame, horizontal plane)")
    ax.set_ylabel("y [mm] (world frame, horizontal plane)")
    ax.set_title("hole: rim points (+-2 std), fitted circle and centre", loc="left")
    if not points and not fit:
        ax.text(0.5, 0.5, "no rim points and no circle fit in RESULT.json", transform=ax.transAxes,
                ha="center", va="center")
    handles = ax.get_legend_handles_labels()[0] + handles
    legend_ax.legend(handles=handles, loc="upper left", fontsize=9, frameon=False)
    fig.subplots_adjust(left=0.07, right=0.98, top=0.94, bottom=0.08)
    png, svg = save(fig, directory, "hole")
    return {"png": png, "svg": svg, "csv": write_csv(directory / "hole.csv", HEADER, rows)}


def _frame(ax, rows):
    """A square view of everything drawn, the hole in the middle."""
    xs, ys = [], []
    for r in rows:
        if r[0] == "centre_ellipse_95":
            continue
        radius = r[9] if r[9] is not None and math.isfinite(r[9]) else 0.0
        xs += [r[5] - radius, r[5] + radius]
        ys += [r[6] - radius, r[6] + radius]
    if xs:
        half = 0.5 * max(max(xs) - min(xs), max(ys) - min(ys), 1e-6) * 1.15
        cx, cy = 0.5 * (max(xs) + min(xs)), 0.5 * (max(ys) + min(ys))
        ax.set_xlim(cx - half, cx + half)
        ax.set_ylim(cy - half, cy + half)


def _zoom(ax, fit, ellipse, truth):
    """The centre magnified, in um from the fitted centre: the ellipse is
    microns wide where the hole is millimetres."""
    um = 1000.0  # per mm
    ax.add_patch(Ellipse((0.0, 0.0), 2 * ellipse[7] * um, 2 * ellipse[8] * um, fill=True,
                         facecolor=ELLIPSE_COLOUR, edgecolor=FIT_COLOUR, lw=1.0))
    ax.plot(0.0, 0.0, "x", color=FIT_COLOUR, ms=9, mew=1.5)
    half = 1.5 * max(ellipse[7], ellipse[8]) * um
    if truth:
        dx, dy = (truth[5] - fit[5]) * um, (truth[6] - fit[6]) * um
        ax.plot(dx, dy, "+", color=TRUTH_COLOUR, ms=12, mew=1.5)
        half = max(half, 1.3 * max(abs(dx), abs(dy)))
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal", adjustable="box")
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.yaxis.set_major_locator(MaxNLocator(5))
    ax.set_title("centre magnified: 95% ellipse", fontsize=10)
    ax.set_xlabel("x - fitted centre x [um]")
    ax.set_ylabel("y - fitted centre y [um]")
