"""The map of a sweep over two axes: the best scheme (categorical) and the best criterion value."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from dualarm_opt.selection import CRITERION_UNITS

#: One colour per distinct best scheme; beyond 20 the colours repeat.
_COLOURS = [f"C{k}" for k in range(10)] + ["#aec7e8", "#ffbb78", "#98df8a", "#ff9896",
                                           "#c5b0d5", "#c49c94", "#f7b6d2", "#c7c7c7",
                                           "#dbdb8d", "#9edae5"]


def plot_sweep_map(
    summary: Sequence[Mapping[str, Any]],
    x_axis: str,
    y_axis: str | None,
    criterion: str,
    select: Mapping[str, Any],
    labels: Mapping[str, str] | None = None,
) -> Figure:
    """The best scheme and its value over two axes (or one, ``y_axis`` None).

    Parameters
    ----------
    summary
        Rows of ``summary.csv`` (:func:`~dualarm_opt.sweep.run.run_sweep`'s summary).
    x_axis, y_axis
        Axis names.
    criterion
        Whose best scheme and value to map.
    select
        Values the other columns must have: the trajectory, solver, seed and
        every other axis.
    labels
        Scheme labels by joints text, for the legend (default the joints).
    """
    rows = [r for r in summary if r["criterion"] == criterion
            and all(r[k] == v for k, v in select.items())]
    xs = sorted({float(r[x_axis]) for r in rows})
    ys = sorted({float(r[y_axis]) for r in rows}) if y_axis else [0.0]
    names = labels or {}
    categories: list[str] = []
    best = np.full((len(ys), len(xs)), -1)
    value = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        i, j = ys.index(float(r[y_axis])) if y_axis else 0, xs.index(float(r[x_axis]))
        if r["status"] != "ok":
            continue
        if r["best_joints"] not in categories:
            categories.append(r["best_joints"])
        best[i, j] = categories.index(r["best_joints"])
        value[i, j] = float(r["best_value"])
    fig = Figure(figsize=(9.5, 4.6), layout="constrained")
    left, right = fig.subplots(1, 2)
    colours = [_COLOURS[k % len(_COLOURS)] for k in range(max(len(categories), 1))]
    shown = np.ma.masked_less(best, 0)
    left.pcolormesh(_edges(xs), _edges(ys), shown, cmap=ListedColormap(colours),
                    vmin=-0.5, vmax=len(colours) - 0.5)
    handles = [Patch(color=colours[k], label=_tie_label(c, names))
               for k, c in enumerate(categories)]
    if np.any(best < 0):
        handles.append(Patch(facecolor="white", edgecolor="k", hatch="//", label="failed"))
    fig.legend(handles=handles, fontsize="small", loc="outside lower center", ncols=2)
    left.set_title(f"best scheme by {criterion}")
    mesh = right.pcolormesh(_edges(xs), _edges(ys), np.ma.masked_invalid(value),
                            cmap="viridis")
    fig.colorbar(mesh, ax=right, label=f"best {criterion} [{CRITERION_UNITS[criterion]}]")
    right.set_title(f"best {criterion}")
    for ax in (left, right):
        ax.set_facecolor("white")
        for i, j in zip(*np.nonzero(best < 0), strict=True):
            ax.fill_between(_edges(xs)[j:j + 2], _edges(ys)[i], _edges(ys)[i + 1],
                            facecolor="none", edgecolor="k", hatch="//")
        ax.set_xlabel(x_axis)
        ax.set_ylabel(y_axis or "")
        ax.set_xticks(xs)
        ax.set_yticks(ys if y_axis else [])
    fixed = ", ".join(f"{k} = {v}" for k, v in select.items())
    fig.suptitle(f"Sweep over {x_axis}{f' and {y_axis}' if y_axis else ''} ({fixed})")
    return fig


def _tie_label(best: str, labels: Mapping[str, str]) -> str:
    """The best scheme's label; for a tie, the first and how many tie."""
    schemes = best.split("|")
    first = labels.get(schemes[0], schemes[0])
    return first if len(schemes) == 1 else f"{first} and {len(schemes) - 1} tied"


def _edges(values: Sequence[float]) -> np.ndarray:
    """Cell edges around sorted centres (unit width for a single value)."""
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    middle = (v[1:] + v[:-1]) / 2
    return np.concatenate([[2 * v[0] - middle[0]], middle, [2 * v[-1] - middle[-1]]])
