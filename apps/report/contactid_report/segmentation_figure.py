"""Segmentation (paper Fig. 9): the tool position over time under the state of
every sample, with the input's label column beneath and their disagreements.
"""

import pathlib

import matplotlib.pyplot as plt
from matplotlib.patches import Patch

from .bands import draw_band, shade_background, state_legend_handles, strip_axis
from .csv_out import write_csv
from .style import DISAGREE_COLOUR, MM_PER_M, save, state_colours

AXES = ("x", "y", "z")


def _source_name(result):
    labelled = (result.get("run") or {}).get("segmentation") == "labels"
    return "from labels" if labelled else "automatic"


def _disagreements(states, labels):
    if labels is None:
        return None
    return [s is not None and s != lab for s, lab in zip(states, labels)]


def write_csv_data(inputs, directory):
    rows = []
    for k, (traj, states) in enumerate(zip(inputs.trajectories, inputs.states)):
        disagree = _disagreements(states, traj.labels)
        for i in range(len(traj.t)):
            rows.append(
                [k, i, float(traj.t[i])]
                + [float(v) * MM_PER_M for v in traj.position[i]]
                + [
                    states[i],
                    traj.labels[i] if traj.labels is not None else None,
                    disagree[i] if disagree is not None else None,
                ]
            )
    header = ["input", "sample", "t_s", "x_mm", "y_mm", "z_mm", "state", "label", "disagree"]
    return write_csv(directory / "segmentation.csv", header, rows)


def _input_rows(traj):
    # Three position panels and one or three band strips per input.
    return [1.0, 1.0, 1.0, 0.28] + ([0.28, 0.16] if traj.labels is not None else [])


def draw(inputs, directory):
    colours = state_colours(inputs.task)
    source = _source_name(inputs.result)
    ratios, owners = [], []
    for k, traj in enumerate(inputs.trajectories):
        if k:
            ratios.append(0.45)  # a gap between inputs
            owners.append(None)
        for r in _input_rows(traj):
            ratios.append(r)
            owners.append(k)
    height = 1.0 + 1.55 * sum(ratios)
    fig, axes = plt.subplots(
        len(ratios), 1, figsize=(12, height), gridspec_kw={"height_ratios": ratios, "hspace": 0.12}
    )
    axes = list(axes) if len(ratios) > 1 else [axes]
    for ax, owner in zip(axes, owners):
        if owner is None:
            ax.set_visible(False)
    row = 0
    for k, (traj, states) in enumerate(zip(inputs.trajectories, inputs.states)):
        if k:
            row += 1
        count = len(_input_rows(traj))
        mine = axes[row : row + count]
        row += count
        for ax in mine[1:]:
            ax.sharex(mine[0])
        for j, name in enumerate(AXES):
            ax = mine[j]
            shade_background(ax, traj.t, states, colours)
            ax.plot(traj.t, traj.position[:, j] * MM_PER_M, color="#202020", lw=1.0)
            ax.set_ylabel(f"{name} [mm]")
            ax.tick_params(labelbottom=False)
        name = pathlib.Path(traj.path).name
        title = f"input {k}: {name}" if len(inputs.trajectories) > 1 else name
        title = f"{title}: tool position and contact state ({source})"
        draw_band(mine[3], traj.t, states, colours)
        strip_axis(mine[3], source)
        last = mine[3]
        if traj.labels is not None:
            draw_band(mine[4], traj.t, traj.labels, colours)
            strip_axis(mine[4], "label column")
            disagree = _disagreements(states, traj.labels)
            marks = ["x" if d else None for d in disagree]
            draw_band(mine[5], traj.t, marks, {"x": DISAGREE_COLOUR})
            strip_axis(mine[5], "disagree")
            share = 1.0 - sum(disagree) / len(disagree)
            title += (
                f"\n{source} vs label column: {100 * share:.2f}% of {len(disagree)} samples agree"
            )
            last = mine[5]
        mine[0].set_title(title, loc="left", fontsize=10)
        for ax in mine[3:]:
            ax.tick_params(labelbottom=False)
        last.tick_params(labelbottom=True)
        last.set_xlabel("time t [s]")
        mine[0].set_xlim(traj.t[0], traj.t[-1])
    handles = state_legend_handles(inputs.task, colours)
    if any(t.labels is not None for t in inputs.trajectories):
        handles.append(Patch(facecolor=DISAGREE_COLOUR, label="state differs from label"))
    fig.legend(
        handles=handles,
        loc="upper center",
        ncol=min(len(handles), 7),
        title=f"contact states of task '{inputs.task.name}'",
        bbox_to_anchor=(0.5, 1.0),
    )
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.5 / height, top=1.0 - 0.85 / height)
    png, svg = save(fig, directory, "segmentation")
    return {"png": png, "svg": svg, "csv": write_csv_data(inputs, directory)}
