"""Singularity on the path, seen: each candidate's actuation margin along the path."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from dualarm_opt.arrays import FloatArray
from dualarm_opt.physics.singularity import NEAR_SINGULARITY_MARGIN


def plot_margins(times_s: FloatArray, margins: FloatArray, labels: Sequence[str],
                 title: str) -> Figure:
    """The margins (candidates, points) against time [s], the near-singular points marked.

    The margin is the scheme's smallest singular value of its rows of the
    validity matroid (0 at an actuation singularity, 1 at best); below
    :data:`~dualarm_opt.physics.singularity.NEAR_SINGULARITY_MARGIN` a point
    is near a singularity and drawn as a red cross.
    """
    fig = Figure(figsize=(7.0, 3.8), layout="constrained")
    ax = fig.add_subplot()
    for k, (row, label) in enumerate(zip(margins, labels, strict=True)):
        ax.plot(times_s, row, "-", color=f"C{k % 10}", lw=1.4, label=label)
        near = row < NEAR_SINGULARITY_MARGIN
        if near.any():
            ax.plot(times_s[near], row[near], "x", color="C3", ms=7)
    ax.axhline(NEAR_SINGULARITY_MARGIN, color="C3", ls="--", lw=1,
               label=f"near a singularity ({NEAR_SINGULARITY_MARGIN:g})")
    ax.set_yscale("log")
    ax.set_ylim(max(float(np.min(margins)) / 3, 1e-6) if np.size(margins) else 1e-6, 1.2)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("actuation margin")
    ax.set_title(title, fontsize="small")
    ax.legend(fontsize="x-small", loc="lower left")
    return fig
