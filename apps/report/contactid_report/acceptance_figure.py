"""Acceptance test (paper Fig. 3): every contact model's moving-window fit over
time - R^2 and the column-scaled condition number against the paper's
thresholds, and the noise-normalised residual std against 1, where the model
explains the data down to the pose noise (the likelihood method's test).
"""

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .bands import draw_band, strip_axis
from .csv_out import write_csv
from .style import save, state_colours

# R^2 of a wrong model is unbounded below; the axis stops here so that the
# region around the threshold stays readable (the CSV keeps the values).
R2_AXIS_FLOOR = -1.0
RESIDUAL_REFERENCE = 1.0


def _value(v):
    return float(v) if v is not None else math.nan


def series(inputs):
    """[(input, state, {t, r2, condition_number, residual_std, accepted})], and the source name.

    Automatic runs carry every model's fit at every window position
    (segmentation.window_fits); labelled runs only the windows inside each
    state's own segments (windows), without the residual std.
    """
    result = inputs.result
    contact_states = inputs.task.contact_states()
    out = []
    fits = (result.get("segmentation") or {}).get("window_fits")
    if fits:
        for entry in fits:
            k = int(entry["input"])
            for state in contact_states:
                f = entry["states"].get(state)
                if f is None:
                    continue
                out.append(
                    (
                        k,
                        state,
                        {
                            "t": [float(t) for t in f["t"]],
                            "r2": [_value(v) for v in f["r2"]],
                            "condition_number": [_value(v) for v in f["condition_number"]],
                            "residual_std": [_value(v) for v in f["residual_std"]],
                            "accepted": [bool(a) for a in f["accepted"]],
                        },
                    )
                )
        return out, "every window position (segmentation.window_fits)"
    segments = result.get("segments") or []
    for k in range(len(inputs.trajectories)):
        for state in contact_states:
            ws = [
                w
                for w in result.get("windows") or []
                if w.get("state") == state and segments[w["segment"]]["input"] == k
            ]
            if not ws:
                continue
            ws.sort(key=lambda w: w["t"])
            out.append(
                (
                    k,
                    state,
                    {
                        "t": [float(w["t"]) for w in ws],
                        "r2": [_value(w.get("r2")) for w in ws],
                        "condition_number": [_value(w.get("condition_number")) for w in ws],
                        "residual_std": None,
                        "accepted": None,
                    },
                )
            )
    return out, "windows inside each state's labelled segments (windows)"


def write_csv_data(data, task, directory):
    rows = []
    for k, state, f in data:
        for i, t in enumerate(f["t"]):
            rows.append(
                [
                    k,
                    state,
                    t,
                    f["r2"][i],
                    f["condition_number"][i],
                    f["residual_std"][i] if f["residual_std"] is not None else None,
                    f["accepted"][i] if f["accepted"] is not None else None,
                    task.r2_threshold,
                    task.condition_limit,
                    RESIDUAL_REFERENCE,
                ]
            )
    header = [
        "input",
        "state",
        "t_s",
        "r2",
        "condition_number",
        "residual_std",
        "accepted",
        "r2_threshold",
        "condition_limit",
        "residual_std_reference",
    ]
    return write_csv(directory / "acceptance.csv", header, rows)


def _positive(values):
    a = np.asarray(values, float)
    return np.where(a > 0, a, np.nan)  # log axes: a non-positive value is not drawn


def _with_gaps(t, values):
    """Inserts NaN where windows skip time (between a state's segments), so
    that a line does not bridge the gap."""
    t, v = np.asarray(t, float), np.asarray(values, float)
    if len(t) < 3:
        return t, v
    step = np.diff(t)
    gaps = np.where(step > 1.5 * np.median(step))[0] + 1
    return np.insert(t, gaps, np.nan), np.insert(v, gaps, np.nan)


def _r2_floor(data, k):
    values = [v for kk, _, f in data if kk == k for v in f["r2"] if math.isfinite(v)]
    low = min(values, default=0.0)
    return max(R2_AXIS_FLOOR, low - 0.05 * (1.0 - low))


def _draw_input(axes, data, k, inputs, colours, rows):
    task = inputs.task
    mine = [(state, f) for kk, state, f in data if kk == k]
    floor = _r2_floor(data, k)
    for state, f in mine:
        c = colours[state]
        style = {"color": c, "lw": 1.3, "marker": "o", "ms": 2.5}
        axes["r2"].plot(*_with_gaps(f["t"], np.clip(f["r2"], floor, None)), label=state, **style)
        axes["condition_number"].plot(*_with_gaps(f["t"], _positive(f["condition_number"])),
                                      **style)
        if "residual_std" in axes and f["residual_std"] is not None:
            axes["residual_std"].plot(*_with_gaps(f["t"], _positive(f["residual_std"])), **style)
    axes["r2"].axhline(task.r2_threshold, color="k", ls="--", lw=1.2)
    axes["r2"].set_ylim(floor, 1.0 + 0.04 * (1.0 - floor))
    clipped = " (axis stops at {:g})".format(floor) if floor == R2_AXIS_FLOOR else ""
    axes["r2"].set_ylabel(f"R$^2$ [-]{clipped.replace(' (', chr(10) + '(')}")
    axes["condition_number"].axhline(task.condition_limit, color="k", ls="--", lw=1.2)
    axes["condition_number"].set_yscale("log")
    axes["condition_number"].set_ylabel("condition\nnumber [-]")
    if "residual_std" in axes:
        axes["residual_std"].axhline(RESIDUAL_REFERENCE, color="k", ls=":", lw=1.4)
        axes["residual_std"].set_yscale("log")
        axes["residual_std"].set_ylabel("residual std\n[noise stds]")
    if "accepted" in axes:
        ax = axes["accepted"]
        names = [state for state, _ in mine]
        for j, (state, f) in enumerate(mine):
            if f["accepted"] is None:
                continue
            shown = [state if a else None for a in f["accepted"]]
            draw_band(ax, f["t"], shown, colours, y=len(names) - 1 - j + 0.15, height=0.7)
        ax.set_ylim(0, len(names))
        ax.set_yticks([len(names) - 1 - j + 0.5 for j in range(len(names))])
        ax.set_yticklabels(names)
        ax.grid(False)
        ax.set_ylabel("accepted")
    traj = inputs.trajectories[k]
    draw_band(axes["state"], traj.t, inputs.states[k], colours)
    strip_axis(axes["state"], "state")
    axes["state"].set_xlabel("time t [s] (window centre)")
    for name in rows[:-1]:
        axes[name].tick_params(labelbottom=False)
    axes["state"].set_xlim(traj.t[0], traj.t[-1])


def draw(inputs, directory):
    data, source = series(inputs)
    colours = state_colours(inputs.task)
    has_residual = any(f["residual_std"] is not None for _, _, f in data)
    has_accepted = any(f["accepted"] is not None for _, _, f in data)
    rows = ["r2", "condition_number"]
    ratios = [1.0, 1.0]
    if has_residual:
        rows.append("residual_std")
        ratios.append(1.0)
    if has_accepted:
        rows.append("accepted")
        ratios.append(0.1 + 0.12 * len(inputs.task.contact_states()))
    rows.append("state")
    ratios.append(0.2)
    n_inputs = len(inputs.trajectories)
    height = 1.6 + 1.9 * sum(ratios)
    fig, grid = plt.subplots(
        len(rows),
        n_inputs,
        figsize=(max(12, 6 * n_inputs), height),
        gridspec_kw={"height_ratios": ratios, "hspace": 0.12},
        squeeze=False,
    )
    for k in range(n_inputs):
        axes = {name: grid[j][k] for j, name in enumerate(rows)}
        for name in rows[1:]:
            axes[name].sharex(axes["r2"])
        _draw_input(axes, data, k, inputs, colours, rows)
        title = f"input {k}" if n_inputs > 1 else "contact models' window fits"
        axes["r2"].set_title(f"{title} - {source}", loc="left", fontsize=9)
    if not data:
        grid[0][0].text(0.5, 0.5, "no window fits in RESULT.json", transform=grid[0][0].transAxes,
                        ha="center", va="center")
    handles = [
        Line2D([], [], color=colours[s], lw=1.5, marker="o", ms=3, label=s)
        for s in inputs.task.contact_states()
    ]
    handles += [
        Line2D([], [], color="k", ls="--",
               label=f"paper thresholds: R$^2$ >= {inputs.task.r2_threshold:g}, "
               f"condition <= {inputs.task.condition_limit:g}"),
    ]
    if has_residual:
        handles.append(
            Line2D([], [], color="k", ls=":", label="residual std 1: model holds to the noise"))
    labelled = (inputs.result.get("run") or {}).get("segmentation") == "labels"
    how = "from labels" if labelled else f"automatic, method {inputs.task.method}"
    fig.legend(handles=handles, loc="upper center", ncol=min(len(handles), 4),
               bbox_to_anchor=(0.5, 1.0),
               title=f"contact models of task '{inputs.task.name}' (segmentation {how})")
    fig.subplots_adjust(left=0.1, right=0.98, top=1.0 - 1.25 / height, bottom=0.55 / height)
    png, svg = save(fig, directory, "acceptance")
    return {"png": png, "svg": svg, "csv": write_csv_data(data, inputs.task, directory)}
