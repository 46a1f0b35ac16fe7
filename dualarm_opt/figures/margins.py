"""Singularity on the path, seen: each candidate's actuation margin and transmission along it."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from dualarm_opt.arrays import FloatArray
from dualarm_opt.physics.singularity import NEAR_SINGULARITY_MARGIN


def plot_margins(times_s: FloatArray, margins: FloatArray, labels: Sequence[str], title: str,
                 transmissions: FloatArray | None = None,
                 crossings: Sequence[Sequence[int]] = ()) -> Figure:
    """The margins (candidates, points) against time [s], and the transmissions below them.

    The margin is the scheme's smallest singular value of its rows of the
    validity matroid (0 at an actuation singularity, 1 at best); below
    :data:`~dualarm_opt.physics.singularity.NEAR_SINGULARITY_MARGIN` a point
    is near a singularity and drawn as a red cross, on both panels. The
    transmission (candidates, points; optional) is the least output speed
    per unit of actuated speed
    (:meth:`~dualarm_opt.schemes.validity.MobilityAnalysis.transmissions`).
    ``crossings`` (per candidate, the steps k from point k to k + 1 over
    which it crosses an actuation singularity) are shaded red on both panels.
    """
    panels = 1 if transmissions is None else 2
    fig = Figure(figsize=(7.0, 3.8 * panels), layout="constrained")
    axes = fig.subplots(panels, 1, sharex=True, squeeze=False)[:, 0]
    near = margins < NEAR_SINGULARITY_MARGIN
    _panel(axes[0], times_s, margins, near, labels, floor=NEAR_SINGULARITY_MARGIN)
    for ax in axes:
        _shade_crossings(ax, times_s, crossings)
    axes[0].axhline(NEAR_SINGULARITY_MARGIN, color="C3", ls="--", lw=1,
                    label=f"near a singularity ({NEAR_SINGULARITY_MARGIN:g})")
    axes[0].set_ylabel("actuation margin")
    axes[0].set_title(title, fontsize="small")
    axes[0].legend(fontsize="x-small", loc="lower left")
    if transmissions is not None:
        _panel(axes[1], times_s, transmissions, near, labels)
        axes[1].set_ylabel("transmission")
    axes[-1].set_xlabel("time [s]")
    return fig


def _shade_crossings(ax: Axes, times_s: FloatArray, crossings: Sequence[Sequence[int]]) -> None:
    """Each crossing's step shaded, one legend entry for all."""
    steps = sorted({k for steps in crossings for k in steps})
    for n, k in enumerate(steps):
        ax.axvspan(times_s[k], times_s[k + 1], color="C3", alpha=0.25, lw=0,
                   label="crosses a singularity" if n == 0 else None)


def _panel(ax: Axes, times_s: FloatArray, values: FloatArray, near: np.ndarray,
           labels: Sequence[str], floor: float | None = None) -> None:
    """One figure's curves on a log scale, the near-singular points crossed.

    The scale reaches down to ``floor`` at least (the threshold line), if given.
    """
    for k, (row, label) in enumerate(zip(values, labels, strict=True)):
        ax.plot(times_s, row, "-", color=f"C{k % 10}", lw=1.4, label=label)
        if near[k].any():
            ax.plot(times_s[near[k]], np.maximum(row[near[k]], 1e-6), "x", color="C3", ms=7)
    ax.set_yscale("log")
    positive = values[values > 0]
    low = float(positive.min()) if positive.size else 1e-6
    if floor is not None:
        low = min(low, floor)
    ax.set_ylim(max(low / 3, 1e-6), max(1.2, float(values.max(initial=0.0)) * 1.5))
