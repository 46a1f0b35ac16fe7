"""Figures of the paper study (matplotlib, no display needed).

Every function returns a :class:`matplotlib.figure.Figure`; save it with
``fig.savefig(path)``. Axes carry units; joints are labelled with their
1-based numbers across the mechanism and their labels ``S<limb><joint>``
(for the paper's robot 1-7 are arm 1, 8-14 arm 2, S11-S27).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import cycle

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from dualarm_opt.criteria import CRITERIA, CRITERION_UNITS, CriteriaResult, pareto_set
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.metrics import MotionProfile
from dualarm_opt.screws import InputScheme, joint_label
from dualarm_opt.selection import SelectionResult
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
        centres, _ = mechanism.platform_poses(result.q_rad)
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

    Each joint has its own colour and line style, so curves that coincide
    (the wrist joints under exact IK) stay distinguishable; the legend sits
    beside the axes, off the curves.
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
        q_ax.plot(profile.position_times_s, profile.position_rad[:, col], label=label, **kwargs)
        vel_ax.plot(profile.velocity_times_s, profile.velocity_rad_s[:, col], **kwargs)
        acc_ax.plot(profile.acceleration_times_s, profile.acceleration_rad_s2[:, col], **kwargs)
    q_ax.set_ylabel("joint angle [rad]")
    vel_ax.set_ylabel("joint velocity [rad/s]")
    acc_ax.set_ylabel("joint acceleration [rad/s²]")
    acc_ax.set_xlabel("time [s]")
    fig.legend(loc="outside right center", fontsize="small",
               title=f"joint ({mechanism.limbs[limb - 1].name})"
               + ("; bold: actuated" if chosen else ""))
    fig.suptitle(title)
    return fig


def plot_scheme_indices(
    result: SelectionResult, marked: Mapping[str, InputScheme] | None = None
) -> Figure:
    """Q per candidate scheme, one panel per solver, relative to that solver's best.

    Each panel has its own linear axis in percent above the solver's best Q,
    so the differences within a solver are readable. For a stochastic solver
    the bars are the mean over seeds, with the standard deviation as error
    bar and each seed's value as a dot. ``marked`` names schemes to
    highlight (for example the paper's Table 1), by caption.
    """
    names = list(result.selections)
    fig = Figure(figsize=(13, 3.2 * len(names) + 2.2), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(names), 1, sharex=True))
    x = np.arange(len(result.candidates))
    for ax, name in zip(axes, names, strict=True):
        _scheme_panel(ax, result, name, x)
        for caption, scheme in (marked or {}).items():
            if scheme in result.candidates:
                i = result.candidates.index(scheme)
                ax.axvspan(i - 0.45, i + 0.45, color="0.85", zorder=0)
                ax.annotate(caption, (i, 1.0), xycoords=("data", "axes fraction"),
                            ha="center", va="top", fontsize="x-small", rotation=90)
    axes[-1].set_xticks(x, [s.label for s in result.candidates], rotation=90,
                        fontsize="x-small", family="monospace")
    axes[-1].set_xlabel("candidate scheme (actuated joints, labels S<limb><joint>)")
    fig.suptitle(f"Index Q per candidate, trajectory {result.trajectory.name} "
                 "(grey: the paper's best schemes)")
    return fig


def _scheme_panel(ax: Axes, result: SelectionResult, name: str, x: IntArray) -> None:
    study = result.seed_studies.get(name)
    if study is not None:
        q = np.array([[run.score_of(s).q_index for s in result.candidates] for run in study.runs])
        mean = np.array([study.mean_score_of(s).q_index for s in result.candidates])
        best = mean.min()
        std = np.array([study.q_std[s] for s in result.candidates])
        ax.bar(x, 100 * (mean / best - 1), 0.7, yerr=100 * std / best, capsize=2,
               color="C1", label=f"mean of {len(study.runs)} seeds (error bar: std)")
        for row in q:
            ax.plot(x, 100 * (row / best - 1), ".", color="k", ms=3)
        best_schemes: Sequence[InputScheme] = study.mean_best
    else:
        selection = result.selections[name]
        values = np.array([selection.score_of(s).q_index for s in result.candidates])
        best = values.min()
        ax.bar(x, 100 * (values / best - 1), 0.7, color="C0", label=name)
        best_schemes = selection.best
    for s in best_schemes:
        ax.annotate("best", (result.candidates.index(s), 0), ha="center", va="bottom",
                    fontsize="x-small", color="C3")
    ax.set_ylabel(f"{name}: Q above best [%]\n(best Q = {best:.3e} rad²/s⁴)")
    ax.legend(fontsize="small", loc="upper left")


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
        links = mechanism.joint_points(result.q_rad[i])
        centres, _ = mechanism.platform_poses(result.q_rad[i][None])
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


def plot_pareto(
    result: CriteriaResult,
    panels: Sequence[tuple[str, str]],
    marked: Mapping[str, InputScheme] | None = None,
    title: str = "",
) -> Figure:
    """Trade-offs between criteria: one panel per pair, every candidate a point.

    Filled red: the Pareto set over *all* the result's criteria; a black
    line joins each panel's own two-criterion Pareto front. ``marked``
    names schemes to ring and caption (for example the paper's Table 1);
    the recommended scheme is starred. Axes carry each criterion's unit and
    direction (maximised or minimised).
    """
    fig = Figure(figsize=(5.2 * len(panels), 4.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(panels)))
    member = np.array([s in result.pareto for s in result.candidates])
    for ax, (a, b) in zip(axes, panels, strict=True):
        x = result.values[:, result.criteria.index(a)]
        y = result.values[:, result.criteria.index(b)]
        ax.plot(x[~member], y[~member], "o", color="0.6", ms=5, label="dominated")
        ax.plot(x[member], y[member], "o", color="C3", ms=6,
                label=f"Pareto set ({', '.join(result.criteria)})")
        front = pareto_set(np.stack([x, y], axis=1), (a, b))
        order = front[np.argsort(x[front])]
        ax.plot(x[order], y[order], "-", color="k", lw=0.8, label="the panel's own front")
        i = result.recommendation.index
        ax.plot(x[i], y[i], "*", color="gold", mec="k", ms=16, label="recommended")
        for j, (caption, scheme) in enumerate((marked or {}).items()):
            if scheme in result.candidates:
                k = result.candidates.index(scheme)
                ax.plot(x[k], y[k], "o", mfc="none", mec="C0", ms=13, mew=1.8)
                ax.annotate(f"{caption}: {scheme.label}", (x[k], y[k]),
                            xytext=(8, 8 + 10 * j), textcoords="offset points",
                            fontsize="xx-small", color="C0")
        ax.set_xlabel(_criterion_label(a))
        ax.set_ylabel(_criterion_label(b))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize="x-small", loc="best")
    fig.suptitle(title or "Trade-offs between the criteria (blue rings: the paper's schemes)")
    return fig


def _criterion_label(name: str) -> str:
    direction = "larger is better" if CRITERIA[name] else "smaller is better"
    return f"{name} [{CRITERION_UNITS[name]}] ({direction})"
