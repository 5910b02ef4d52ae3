"""Estimates over time (paper Figs. 6 and 10): each parameter's per-window
estimate with its +-2 std band, every state's whole-segment estimate, the
final value with its +-2 std band, the truth when known, and - in automatic
runs - the value each segmentation round fixed.
"""

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .csv_out import write_csv
from .style import MM_PER_M, TRUTH_COLOUR, save, state_colours

FINAL_COLOUR = "#000000"
FINAL_BAND_COLOUR = "#7f7f7f"


def _mm(v):
    return float(v) * MM_PER_M if v is not None else math.nan


def collect(inputs):
    """Rows of what is drawn (HEADER's columns), and the segmentation rounds."""
    result, rows = inputs.result, []
    segments = result.get("segments") or []
    wanted = set(inputs.task.parameters)
    for w in result.get("windows") or []:
        if not w.get("identifiable") or "estimates" not in w:
            continue
        k = segments[w["segment"]]["input"]
        for name, (value, std) in w["estimates"].items():
            if name in wanted:
                rows.append(["window", k, name, w["state"], float(w["t"]), None, None,
                             _mm(value), _mm(std), None])
    for s in result.get("states") or []:
        for name, u in (s.get("unknowns") or {}).items():
            if name not in wanted:
                continue
            for index in s.get("segments") or []:
                seg = segments[index]
                rows.append(["state", seg["input"], name, s["state"], float(seg["t_begin"]),
                             float(seg["t_end"]), None, _mm(u["value"]), _mm(u.get("std")), None])
    for name in inputs.task.parameters:
        p = result["parameters"].get(name)
        if p is not None:
            rows.append(["final", None, name, None, None, None, None, _mm(p["value"]),
                         _mm(p.get("std")), p.get("source")])
        if inputs.truth and name in inputs.truth:
            rows.append(["truth", None, name, None, None, None, None, _mm(inputs.truth[name]),
                         None, None])
    iterations = (result.get("segmentation") or {}).get("iterations") or []
    for i, it in enumerate(iterations, start=1):
        for state, values in (it.get("fixed") or {}).items():
            for name, value in values.items():
                if name in wanted:
                    rows.append(["iteration", None, name, state, None, None, i, _mm(value), None,
                                 None])
    return rows, iterations


HEADER = ["kind", "input", "parameter", "state", "t_s", "t_end_s", "iteration", "value_mm",
          "std_mm", "source"]


def _limits(rows, name):
    """A y range around the final value and the truth that keeps the bulk of the windows."""
    final = [r for r in rows if r[0] == "final" and r[2] == name]
    anchors = []
    for r in rows:
        if r[2] != name or r[0] not in ("final", "truth", "state", "iteration"):
            continue
        std = r[8] if r[8] is not None and math.isfinite(r[8]) else 0.0
        anchors += [r[7] - 2 * std, r[7] + 2 * std] if r[0] in ("final", "truth") else [r[7]]
    windows = np.array([r[7] for r in rows if r[0] == "window" and r[2] == name], float)
    if len(windows) >= 5:
        anchors += list(np.percentile(windows, [20, 80]))
    elif len(windows):
        anchors += list(windows)
    anchors = [a for a in anchors if math.isfinite(a)]
    if not anchors:
        return None
    lo, hi = min(anchors), max(anchors)
    span = hi - lo
    if span <= 0:
        span = abs(final[0][7]) * 0.01 if final and final[0][7] else 1e-3
    return lo - 0.15 * span, hi + 0.15 * span


def _draw_time_panel(ax, rows, name, k, colours):
    for state in colours:
        w = [r for r in rows if r[0] == "window" and r[2] == name and r[1] == k and r[3] == state]
        if w:
            t = np.array([r[4] for r in w])
            v = np.array([r[7] for r in w])
            s = np.array([r[8] for r in w])
            # Windows come in runs per segment; a gap between runs is not bridged.
            breaks = np.where(np.diff(t) > 3 * np.median(np.diff(t)) if len(t) > 1 else [])[0] + 1
            for part in np.split(np.arange(len(t)), breaks):
                ax.fill_between(t[part], v[part] - 2 * s[part], v[part] + 2 * s[part],
                                color=colours[state], alpha=0.15, lw=0)
                ax.plot(t[part], v[part], ".", color=colours[state], ms=3)
        for r in rows:
            if r[0] == "state" and r[2] == name and r[1] == k and r[3] == state:
                ax.fill_between([r[4], r[5]], r[7] - 2 * r[8], r[7] + 2 * r[8],
                                color=colours[state], alpha=0.35, lw=0)
                ax.plot([r[4], r[5]], [r[7], r[7]], color=colours[state], lw=3.0)
    for r in rows:
        if r[2] != name:
            continue
        if r[0] == "final":
            ax.axhspan(r[7] - 2 * r[8], r[7] + 2 * r[8], color=FINAL_BAND_COLOUR, alpha=0.25,
                       lw=0, zorder=0)
            ax.axhline(r[7], color=FINAL_COLOUR, lw=1.4)
        elif r[0] == "truth":
            ax.axhline(r[7], color=TRUTH_COLOUR, ls="--", lw=1.4)


def _draw_iteration_panel(ax, rows, name, colours, rounds):
    for state in colours:
        it = [r for r in rows if r[0] == "iteration" and r[2] == name and r[3] == state]
        if it:
            ax.plot([r[6] for r in it], [r[7] for r in it], color=colours[state], marker="o",
                    ms=4, lw=1.0)
    for r in rows:
        if r[2] == name and r[0] == "final":
            ax.axhspan(r[7] - 2 * r[8], r[7] + 2 * r[8], color=FINAL_BAND_COLOUR, alpha=0.25, lw=0)
            ax.axhline(r[7], color=FINAL_COLOUR, lw=1.4)
        elif r[2] == name and r[0] == "truth":
            ax.axhline(r[7], color=TRUTH_COLOUR, ls="--", lw=1.4)
    ax.set_xticks(range(1, rounds + 1))
    ax.set_xlim(0.5, rounds + 0.5)


def draw(inputs, directory):
    rows, iterations = collect(inputs)
    colours = {s: c for s, c in state_colours(inputs.task).items()
               if s in inputs.task.contact_states()}
    names = inputs.task.parameters
    n_inputs = len(inputs.trajectories)
    columns = n_inputs + (1 if iterations else 0)
    widths = [4.0] * n_inputs + ([1.0] if iterations else [])
    height = 1.6 + 1.7 * len(names)
    fig, grid = plt.subplots(len(names), columns, figsize=(max(12, 5 * n_inputs + 3), height),
                             gridspec_kw={"width_ratios": widths, "hspace": 0.15, "wspace": 0.05},
                             squeeze=False)
    for j, name in enumerate(names):
        limits = _limits(rows, name)
        final = next((r for r in rows if r[0] == "final" and r[2] == name), None)
        for k in range(n_inputs):
            ax = grid[j][k]
            if j:
                ax.sharex(grid[0][k])
            _draw_time_panel(ax, rows, name, k, colours)
            ax.set_xlim(inputs.trajectories[k].t[0], inputs.trajectories[k].t[-1])
            if k == 0:
                ax.set_ylabel(f"{name}\n[mm]")
            else:
                ax.tick_params(labelleft=False)
            if j < len(names) - 1:
                ax.tick_params(labelbottom=False)
            else:
                ax.set_xlabel("time t [s] (window centre)")
            if final is None:
                ax.text(0.5, 0.5, "not identified", transform=ax.transAxes, ha="center",
                        va="center", fontsize=11, color="#a00000")
            else:
                ax.text(0.005, 0.95, f"final {final[7]:.4f} +- {final[8]:.4f} mm ({final[9]})",
                        transform=ax.transAxes, ha="left", va="top", fontsize=8.5,
                        bbox={"facecolor": "white", "alpha": 0.8, "lw": 0})
            if limits:
                ax.set_ylim(*limits)
            ax.ticklabel_format(axis="y", useOffset=False)
        if iterations:
            ax = grid[j][-1]
            ax.sharey(grid[j][0])
            _draw_iteration_panel(ax, rows, name, colours, len(iterations))
            ax.tick_params(labelleft=False)
            if j < len(names) - 1:
                ax.tick_params(labelbottom=False)
            else:
                ax.set_xlabel("segmentation round")
    for k in range(n_inputs):
        grid[0][k].set_title(f"input {k}" if n_inputs > 1 else "per-window and per-state estimates",
                             loc="left", fontsize=9)
    if iterations:
        changed = ", ".join(str(it.get("changed_samples")) for it in iterations)
        grid[0][-1].set_title(f"values fixed per round\n(changed samples: {changed})", fontsize=8.5)
    drawn = {r[3] for r in rows if r[0] in ("window", "state")}
    handles = [Patch(facecolor=c, alpha=0.5,
                     label=f"{s}: windows (dots, +-2 std) / whole segments (bar)")
               for s, c in colours.items() if s in drawn]
    handles += [Line2D([], [], color=FINAL_COLOUR, lw=1.4, label="final value"),
                Patch(facecolor=FINAL_BAND_COLOUR, alpha=0.35, label="final +-2 std")]
    if inputs.truth:
        handles.append(Line2D([], [], color=TRUTH_COLOUR, ls="--", lw=1.4, label="truth"))
    fig.legend(handles=handles, loc="upper center", ncol=min(len(handles), 4),
               title=f"parameters of task '{inputs.task.name}'")
    fig.subplots_adjust(left=0.09, right=0.98, top=1.0 - 1.1 / height, bottom=0.5 / height)
    png, svg = save(fig, directory, "estimates")
    return {"png": png, "svg": svg, "csv": write_csv(directory / "estimates.csv", HEADER, rows)}
