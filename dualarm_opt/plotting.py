"""Figures of the paper study (matplotlib, no display needed).

Every function returns a :class:`matplotlib.figure.Figure`; save it with
``fig.savefig(path)``. Axes carry units.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from dualarm_opt.metrics import MotionProfile
from dualarm_opt.model import JOINTS_PER_ARM, DualArmRobot
from dualarm_opt.selection import SelectionResult
from dualarm_opt.solvers import TrajectoryIKResult


def plot_planned_vs_solved(
    robot: DualArmRobot, results: Mapping[str, TrajectoryIKResult]
) -> Figure:
    """Planned platform path and the path reached by each solver (paper Fig. 4).

    Left: the XY path [mm]. Right: the platform-centre error of each point
    [mm], on a log scale, from each arm's FK.
    """
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    path_ax, err_ax = fig.subplots(1, 2)
    first = next(iter(results.values()))
    planned = first.trajectory.centres_mm
    path_ax.plot(planned[:, 0], planned[:, 1], "k-", lw=3, alpha=0.3, label="planned")
    markers = iter(["o", "x", "+", "s"])
    for name, result in results.items():
        centres, _ = robot.platform_poses(result.q_rad)
        marker = next(markers, ".")
        path_ax.plot(centres[:, 0, 0], centres[:, 0, 1], marker, ms=4, mfc="none",
                     label=f"{name} (arm 1 FK)")
        error = np.linalg.norm(centres - planned[:, None, :], axis=2).max(axis=1)
        err_ax.semilogy(np.arange(len(error)), np.maximum(error, 1e-16), marker, ms=4,
                        mfc="none", label=name)
    path_ax.set_xlabel("X [mm]")
    path_ax.set_ylabel("Y [mm]")
    path_ax.set_aspect("equal", adjustable="datalim")
    path_ax.set_title(f"Platform centre, trajectory {first.trajectory.name}")
    path_ax.legend()
    err_ax.set_xlabel("trajectory point")
    err_ax.set_ylabel("platform centre error, worst arm [mm]")
    err_ax.set_title("Solved vs planned")
    err_ax.legend()
    return fig


def plot_joint_motion(profile: MotionProfile, arm: int, title: str) -> Figure:
    """Velocity and acceleration curves of one arm's 7 joints (paper Figs. 6-9).

    Parameters
    ----------
    profile
        Motion of all 14 joints.
    arm
        1 or 2.
    title
        Figure title.
    """
    fig = Figure(figsize=(11, 6), layout="constrained")
    vel_ax, acc_ax = fig.subplots(2, 1, sharex=True)
    cols = slice((arm - 1) * JOINTS_PER_ARM, arm * JOINTS_PER_ARM)
    for j, (v, a) in enumerate(zip(profile.velocity_rad_s[:, cols].T,
                                   profile.acceleration_rad_s2[:, cols].T, strict=True)):
        vel_ax.plot(profile.velocity_times_s, v, label=f"vel{j + 1}")
        acc_ax.plot(profile.acceleration_times_s, a, label=f"acc{j + 1}")
    vel_ax.set_ylabel("joint velocity [rad/s]")
    acc_ax.set_ylabel("joint acceleration [rad/s²]")
    acc_ax.set_xlabel("time [s]")
    vel_ax.legend(ncol=7, fontsize="small")
    acc_ax.legend(ncol=7, fontsize="small")
    fig.suptitle(title)
    return fig


def plot_scheme_indices(result: SelectionResult) -> Figure:
    """Bar chart of Q per candidate scheme and solver (log scale)."""
    fig = Figure(figsize=(12, 5), layout="constrained")
    ax = fig.subplots()
    names = list(result.selections)
    x = np.arange(len(result.candidates))
    width = 0.8 / len(names)
    for k, name in enumerate(names):
        selection = result.selections[name]
        values = [selection.score_of(s).q_index for s in result.candidates]
        ax.bar(x + (k - (len(names) - 1) / 2) * width, values, width, label=name)
        for s in selection.best:
            i = result.candidates.index(s)
            ax.annotate("best", (x[i] + (k - (len(names) - 1) / 2) * width, values[i]),
                        ha="center", va="bottom", fontsize="x-small", rotation=90)
    ax.set_yscale("log")
    ax.set_xticks(x, ["".join(f"{j:>3}" for j in s.joints) for s in result.candidates],
                  rotation=90, fontsize="x-small")
    ax.set_xlabel("candidate scheme (actuated joints)")
    ax.set_ylabel("Q = sum of acceleration variances [rad²/s⁴]")
    ax.set_title(f"Index Q per candidate, trajectory {result.trajectory.name}")
    ax.legend()
    return fig
