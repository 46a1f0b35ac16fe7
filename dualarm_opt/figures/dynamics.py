"""The motor-sizing figure of a scheme's dynamics: each actuator's force against its speed."""

from __future__ import annotations

import io

import numpy as np
from matplotlib.figure import Figure

from dualarm_opt.mechanism import Mechanism
from dualarm_opt.physics.dynamics import SchemeDynamics, check_regular
from dualarm_opt.schemes import actuator_names


def plot_torque_speed(mechanism: Mechanism, result: SchemeDynamics) -> Figure:
    """The motor-sizing picture: each actuator's force against its speed, peak and RMS marked.

    A scheme singular at a point has no finite forces to draw
    (:func:`~dualarm_opt.physics.dynamics.check_regular` refuses it); one that
    crosses a singularity between two points says so in the title, since its
    forces are unbounded between them.
    """
    check_regular(result)
    names = actuator_names(mechanism, result.scheme.joints)
    columns = 4
    rows = -(-len(names) // columns)
    fig = Figure(figsize=(3.2 * columns, 2.8 * rows), layout="constrained")
    axes = fig.subplots(rows, columns, squeeze=False).ravel()
    prismatic = mechanism.prismatic[list(result.scheme.positions)]
    for k, (ax, name) in enumerate(zip(axes, names, strict=False)):
        torque, speed = result.torques[:, k], result.speeds[:, k]
        ax.plot(speed, torque, "-", color="C0", lw=1.5)
        peak, rms = np.abs(torque).max(), result.rms_torques[k]
        ax.axhline(peak, color="C3", ls="--", lw=1, label=f"peak {peak:.3g}")
        ax.axhline(-peak, color="C3", ls="--", lw=1)
        ax.axhline(rms, color="C2", ls=":", lw=1.5, label=f"RMS {rms:.3g}")
        ax.axhline(-rms, color="C2", ls=":", lw=1.5)
        force, rate = ("N", "m/s") if prismatic[k] else ("N m", "rad/s")
        ax.set_title(f"joint {result.scheme.joints[k]} ({name})", fontsize="small")
        ax.set_xlabel(f"speed [{rate}]")
        ax.set_ylabel(f"force [{force}]")
        ax.legend(fontsize="x-small", loc="best")
    for ax in axes[len(names):]:
        ax.set_visible(False)
    title = f"Actuator force against speed, scheme {result.scheme.label}"
    found = result.singularity
    if found is not None and found.crossings:
        pairs = ", ".join(f"{i}-{i + 1}" for i in found.crossings)
        title += (f"\ncrosses an actuation singularity between points {pairs}: "
                  "the forces are unbounded there, not as sampled")
    fig.suptitle(title)
    return fig


def png_bytes(fig: Figure) -> bytes:
    """The figure as a PNG file's bytes (to write atomically)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    return buffer.getvalue()
