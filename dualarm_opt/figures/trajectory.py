"""Figures of a trajectory solve: the planned and reached paths, joint motion, the limbs.

Every function returns a :class:`matplotlib.figure.Figure`; save it with
``fig.savefig(path)``. Axes carry units; joints are labelled with their
1-based numbers across the mechanism and their labels ``S<limb><joint>``
(for the paper's robot 1-7 are arm 1, 8-14 arm 2, S11-S27).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import cycle

import numpy as np
from matplotlib.figure import Figure

from dualarm_opt.mechanism import Limb, Mechanism
from dualarm_opt.physics.motion import MotionProfile
from dualarm_opt.schemes import InputScheme, joint_label
from dualarm_opt.solvers import TrajectoryIKResult

IntArray = np.ndarray[tuple[int], np.dtype[np.int64]]

#: Line styles that keep coinciding curves apart: each joint has its own pair.
_STYLES = [("-", 2.2), ("--", 2.0), (":", 2.6), ("-.", 1.8), ((0, (5, 1)), 1.6),
           ((0, (1, 1)), 2.2), ((0, (3, 1, 1, 1)), 1.6)]
#: Below this platform error [mm] the symlog axis is linear, so exact zeros show as 0.
_EXACT_MM = 1e-14


def numbered_label(joint: int, limb_sizes: Sequence[int]) -> str:
    """``"8 (S21)"`` for joint 8 of the paper's robot: the 1-based number and its label."""
    return f"{joint} ({joint_label(joint, limb_sizes)})"


def plot_planned_vs_solved(
    mechanism: Mechanism, results: Mapping[str, TrajectoryIKResult]
) -> Figure:
    """Planned platform path and the path reached by each solver (paper Fig. 4).

    Top view (X-Y) and side view (X-Z) of the platform centre implied by limb
    1's FK, with the planned path drawn on top as a thin line; then the
    platform-centre error of each point [mm] for the worst limb and the
    closure gap (the largest distance between the platform centres the limbs
    imply), on a symmetric-log axis that is linear below 1e-14 mm, so that
    exact zeros show as zeros.
    """
    fig = Figure(figsize=(13, 4.6), layout="constrained")
    top_ax, side_ax, err_ax = fig.subplots(1, 3)
    first = next(iter(results.values()))
    planned = first.trajectory.centres_mm
    markers = cycle(["o", "x", "+", "s"])
    for k, (name, result) in enumerate(results.items()):
        centres, _ = mechanism.platform_poses(result.q)
        marker, colour = next(markers), f"C{k}"
        for ax, (i, j) in ((top_ax, (0, 1)), (side_ax, (0, 2))):
            ax.plot(centres[:, 0, i], centres[:, 0, j], marker, color=colour, ms=5, mfc="none",
                    label=f"{name} (limb 1 FK)")
        points = np.arange(result.trajectory.n_points)
        err_ax.plot(points, result.platform_error_mm.max(axis=1), marker, color=colour, ms=4,
                    mfc="none", label=f"{name}: worst limb vs planned")
        err_ax.plot(points, result.closure_gap_mm, "-", color=colour, lw=1,
                    label=f"{name}: between limbs (closure gap)")
    for ax, (i, j), title in ((top_ax, (0, 1), "top view"), (side_ax, (0, 2), "side view")):
        ax.plot(planned[:, i], planned[:, j], "k-", lw=0.8, zorder=5, label="planned")
        ax.set_xlabel("X [mm]")
        ax.set_ylabel(f"{'XYZ'[j]} [mm]")
        ax.set_title(f"Platform centre, {title}, trajectory {first.trajectory.name}")
        ax.legend(fontsize="small")
    top_ax.set_aspect("equal", adjustable="datalim")
    z = planned[:, 2]
    margin_mm = 0.75 * max(float(np.ptp(planned, axis=0).max()), 1.0)
    side_ax.set_ylim(z.min() - margin_mm, z.max() + margin_mm)
    err_ax.set_yscale("symlog", linthresh=_EXACT_MM)
    err_ax.set_ylim(bottom=0)
    err_ax.set_xlabel("trajectory point")
    err_ax.set_ylabel("platform centre error [mm] (symlog: 0 is exact)")
    err_ax.set_title("Solved vs planned, and closure of the chain")
    err_ax.legend(fontsize="small", loc="center right")
    return fig


def plot_joint_motion(
    profile: MotionProfile, mechanism: Mechanism, limb: int, title: str,
    actuated: InputScheme | None = None,
) -> Figure:
    """Angle, velocity and acceleration curves of one limb's joints (paper Figs. 6-9).

    Each joint has its own colour and line style, so curves that coincide
    (the wrist joints under exact IK) stay distinguishable; the legend sits
    beside the axes, off the curves.

    Parameters
    ----------
    profile
        Motion of every joint of the mechanism.
    mechanism
        The mechanism (for the limbs' joints).
    limb
        1-based limb number.
    title
        Figure title.
    actuated
        A scheme whose actuated joints are drawn bold and marked ``actuated``
        in the legend (for example the selected scheme).
    """
    fig = Figure(figsize=(12, 8), layout="constrained")
    q_ax, vel_ax, acc_ax = fig.subplots(3, 1, sharex=True)
    chosen = set(actuated.joints) if actuated is not None else set()
    cols = range(mechanism.n_joints)[mechanism.limb_slices[limb - 1]]
    names = [j.name for j in mechanism.limbs[limb - 1].independent_joints]
    for k, (col, name) in enumerate(zip(cols, names, strict=True)):
        joint = col + 1
        style, width = _STYLES[k % len(_STYLES)]
        bold = joint in chosen
        label = (f"{numbered_label(joint, mechanism.limb_sizes)} {name}"
                 + (", actuated" if bold else ""))
        kwargs = {"ls": style, "lw": width * (1.4 if bold else 0.8), "color": f"C{k % 10}"}
        q_ax.plot(profile.position_times_s, profile.position[:, col], label=label, **kwargs)
        vel_ax.plot(profile.velocity_times_s, profile.velocity[:, col], **kwargs)
        acc_ax.plot(profile.acceleration_times_s, profile.acceleration[:, col], **kwargs)
    for ax, (quantity, suffix) in zip((q_ax, vel_ax, acc_ax), _MOTION_AXES, strict=True):
        ax.set_ylabel(joint_axis_label(mechanism.limbs[limb - 1], quantity, suffix))
    acc_ax.set_xlabel("time [s]")
    fig.legend(loc="outside right center", fontsize="small",
               title=f"joint ({mechanism.limbs[limb - 1].name})"
               + ("; bold: actuated" if chosen else ""))
    fig.suptitle(title)
    return fig


#: The joint motion figure's axes: the quantity and the per-time suffix of its unit.
_MOTION_AXES = (("angle", ""), ("velocity", "/s"), ("acceleration", "/s²"))


def joint_axis_label(limb: Limb, quantity: str, suffix: str = "") -> str:
    """An axis label of a limb's joint values or their rates, with every joint's unit.

    ``quantity`` (``"angle"``, ``"velocity"``, ...) and ``suffix`` (``"/s"``)
    as the label should say them; a prismatic joint's values are in mm, so
    a limb with one is labelled ``joint value``, its prismatic joints named:
    ``joint velocity [rad/s; mm/s: leg1]``.

    Examples
    --------
    >>> from dualarm_opt import get_mechanism
    >>> joint_axis_label(get_mechanism("stewart").limbs[0], "velocity", "/s")
    'joint velocity [rad/s; mm/s: leg1]'
    """
    sliding = [j.name for j in limb.independent_joints if j.kind == "prismatic"]
    if not sliding:
        return f"joint {quantity} [rad{suffix}]"
    if len(sliding) == limb.n_independent:
        return f"joint {'position' if quantity == 'angle' else quantity} [mm{suffix}]"
    name = "value" if quantity == "angle" else quantity
    return f"joint {name} [rad{suffix}; mm{suffix}: {', '.join(sliding)}]"


def plot_robot(
    mechanism: Mechanism, result: TrajectoryIKResult, points: Sequence[int] | None = None
) -> Figure:
    """The limbs and the platform at some points of a solved trajectory (3-D).

    Parameters
    ----------
    mechanism
        The mechanism (for the link geometry: every joint frame's origin).
    result
        A trajectory solve; its joint values place the limbs.
    points
        0-based trajectory points to draw (default the start, middle and end).
    """
    n = result.trajectory.n_points
    chosen = list(points) if points is not None else [0, n // 2, n - 1]
    fig = Figure(figsize=(9, 7), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    path = result.trajectory.centres_mm
    ax.plot(path[:, 0], path[:, 1], path[:, 2], "k-", lw=0.8, label="planned platform path")
    bases = np.array([limb.base[:3, 3] for limb in mechanism.limbs])
    ax.plot(*bases.T, "-", color="0.4", lw=6, alpha=0.6, label="bases (static platform)")
    for k, i in enumerate(chosen):
        links = mechanism.joint_points(result.q[i])
        centres, _ = mechanism.platform_poses(result.q[i][None])
        colour = f"C{k}"
        for limb, limb_points in enumerate(links):
            ax.plot(*limb_points.T, "-o", color=colour, ms=3, lw=2,
                    label=f"point {i} (t = {result.trajectory.times_s[i]:.1f} s)"
                    if limb == 0 else None)
            ax.plot(*np.stack([limb_points[-1], centres[0, 0]]).T, "-", color=colour,
                    lw=5, alpha=0.5)
        ax.plot(*centres[0, 0], "s", color=colour, ms=6)
    ax.set_xlabel("X [mm]")
    ax.set_ylabel("Y [mm]")
    ax.set_zlabel("Z [mm]")
    ax.set_title(f"Limbs and platform (thick), {result.solver} on trajectory "
                 f"{result.trajectory.name}")
    ax.set_aspect("equal")
    ax.legend(fontsize="small", loc="upper left")
    return fig




