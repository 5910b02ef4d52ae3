"""State bands: runs of equal state drawn as coloured spans over time."""

import numpy as np
from matplotlib.patches import Patch

from .style import NO_CONTACT_COLOUR, UNCOVERED_COLOUR


def sample_edges(t):
    """Span edges of each sample: midpoints between neighbours, half a step beyond the ends."""
    t = np.asarray(t, float)
    if len(t) == 1:
        return np.array([t[0] - 0.5, t[0] + 0.5])
    mid = 0.5 * (t[1:] + t[:-1])
    return np.concatenate([[t[0] - (mid[0] - t[0])], mid, [t[-1] + (t[-1] - mid[-1])]])


def runs(values):
    """[(first, last, value)] of maximal runs of equal values."""
    out, start = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or values[i] != values[start]:
            out.append((start, i - 1, values[start]))
            start = i
    return out


def draw_band(ax, t, states, colours, y=0.0, height=1.0, alpha=1.0):
    """Fills [y, y+height] with each run's state colour."""
    edges = sample_edges(t)
    for first, last, state in runs(states):
        colour = colours.get(state, UNCOVERED_COLOUR) if state is not None else UNCOVERED_COLOUR
        ax.broken_barh(
            [(edges[first], edges[last + 1] - edges[first])],
            (y, height),
            facecolors=colour,
            edgecolor="none",
            alpha=alpha,
        )


def shade_background(ax, t, states, colours, alpha=0.25):
    """Contact states as faint vertical spans behind a plot (free left white)."""
    edges = sample_edges(t)
    for first, last, state in runs(states):
        colour = colours.get(state) if state is not None else None
        if colour is None or colour == NO_CONTACT_COLOUR:
            continue
        ax.axvspan(edges[first], edges[last + 1], color=colour, alpha=alpha, lw=0, zorder=0)


def strip_axis(ax, name):
    """A band axis: no y ticks, the band's name as its label, horizontal."""
    ax.set_ylim(0, 1)
    ax.set_yticks([])
    ax.grid(False)
    ax.set_ylabel(name, rotation=0, ha="right", va="center")


def state_legend_handles(task, colours):
    return [
        Patch(facecolor=colours[name], edgecolor="#808080",
              label=name + ("" if c else " (no contact)"))
        for name, c in task.states
    ]
