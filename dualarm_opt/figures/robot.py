"""The robot drawn: its links, joints and axes at a configuration, a scheme's motors marked.

Any mechanism is drawn as its tree (a limbs-and-platform mechanism through
:func:`~dualarm_opt.mechanism.tree.from_limbs.limbs_tree`): every link as a
segment from its parent link's origin to its own (the joint's origin after
the joint's motion, so the segments follow the forward kinematics), each
independent joint as a dot with a short line along its axis, the output
frames as stars, and the actuated joints of a scheme as large red markers
(the designers' motors, where named, as blue rings beside them), each
numbered as the joint tables number them (1-based). The data
of a drawing (:class:`RobotDrawing`) is computed first and kept, so the
tests compare what is drawn with the kinematics. :func:`plot_motion` draws a
strip of poses along a path, :func:`motion_gif` an animation of it, each
pose coloured by the scheme's actuation margin.
"""

from __future__ import annotations

import tempfile
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.mechanism.visuals import Visuals

#: Length of a drawn joint axis, as a fraction of the robot's size.
AXIS_FRACTION = 0.06
#: The most poses an animation shows.
MAX_GIF_FRAMES = 30


@dataclass(frozen=True)
class RobotDrawing:
    """What a drawing shows, in the root frame [mm].

    Attributes
    ----------
    segments
        Every link as a segment (s, 2, 3): from its parent link's origin to its own.
    joints
        Every independent joint's origin (n, 3), in the tree's joint order.
    axes
        Every independent joint's unit axis in the root frame (n, 3).
    actuated
        The scheme's actuated joints (0-based), drawn as motors.
    designers
        The designers' motors (0-based), if any.
    outputs
        The output frames' origins (k, 3).
    meshes
        The URDF's visual meshes at this configuration, as triangles (t, 3, 3);
        none unless asked for (:func:`~dualarm_opt.mechanism.visuals.load_visuals`).
    """

    segments: FloatArray
    joints: FloatArray
    axes: FloatArray
    actuated: tuple[int, ...]
    designers: tuple[int, ...]
    outputs: FloatArray
    meshes: FloatArray = field(default_factory=lambda: np.zeros((0, 3, 3)))


def robot_drawing(tree: TreeMechanism, q: FloatArray, actuated: Sequence[int] = (),
                  designers: Sequence[int] = (), visuals: Visuals | None = None) -> RobotDrawing:
    """The drawing of ``tree`` at ``q`` [rad, or mm] with the motors ``actuated`` marked.

    With ``visuals``, their meshes are placed on their links' poses at ``q``.
    """
    poses = tree.link_poses(q)  # the root's, then each joint's child link's
    parent_index = {tree.root: 0, **{tj.child: k + 1 for k, tj in enumerate(tree.tree_joints)}}
    placed = [mesh.triangles_mm @ poses[parent_index[mesh.link]][:3, :3].T
              + poses[parent_index[mesh.link]][:3, 3]
              for mesh in (visuals.meshes if visuals is not None else ())
              if mesh.link in parent_index]
    segments, joints, axes = [], [], []
    for k, tj in enumerate(tree.tree_joints):
        start, end = poses[parent_index[tj.parent]][:3, 3], poses[k + 1][:3, 3]
        if np.linalg.norm(end - start) > 0:
            segments.append([start, end])
        if tj.joint.independent:
            joints.append(end)
            axes.append(poses[k + 1][:3, :3] @ tj.joint.axis)
    frames = tree.loop_frame_poses(q) if tree.output_frames else {}
    outputs = np.array([frames[f][:3, 3] for f in tree.output_frames]).reshape(-1, 3)
    return RobotDrawing(np.array(segments).reshape(-1, 2, 3), np.array(joints).reshape(-1, 3),
                        np.array(axes).reshape(-1, 3), tuple(int(j) for j in actuated),
                        tuple(int(j) for j in designers), outputs,
                        np.concatenate(placed) if placed else np.zeros((0, 3, 3)))


def _size(drawing: RobotDrawing) -> float:
    points = drawing.segments.reshape(-1, 3)
    return float(np.ptp(points, axis=0).max()) if points.size else 1.0


def _draw(ax: Any, drawing: RobotDrawing, colour: Any = "0.35", marks: bool = True) -> None:
    """One pose on 3D axes: meshes, segments, joints, axes; motors and outputs if ``marks``."""
    if len(drawing.meshes):
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

        ax.computed_zorder = False  # the marks stay above the meshes
        ax.add_collection3d(Poly3DCollection(drawing.meshes, facecolor="0.75", edgecolor="none",
                                             alpha=0.35, zorder=0))
    for start, end in drawing.segments:
        ax.plot(*np.c_[start, end], color=colour, lw=1.6, solid_capstyle="round")
    length = AXIS_FRACTION * _size(drawing)
    for point, axis in zip(drawing.joints, drawing.axes, strict=True):
        ax.plot(*np.c_[point - axis * length / 2, point + axis * length / 2], color="0.6",
                lw=0.8)
    if not marks:
        return
    ax.scatter(*drawing.joints.T, s=8, color="0.2", depthshade=False)
    if drawing.actuated:
        ax.scatter(*drawing.joints[list(drawing.actuated)].T, s=90, color="C3",
                   depthshade=False, label="motors of the scheme", zorder=5)
    if drawing.designers:
        ax.scatter(*drawing.joints[list(drawing.designers)].T, s=220, facecolors="none",
                   edgecolors="C0", linewidths=1.5, depthshade=False, label="designers' motors")
    if drawing.outputs.size:
        ax.scatter(*drawing.outputs.T, s=140, marker="*", color="C2", depthshade=False,
                   label="output frame")
    _number_motors(ax, drawing)


def _number_motors(ax: Any, drawing: RobotDrawing) -> None:
    """Each marked joint's number beside it; joints at one point share one label ("1,2")."""
    at: dict[tuple[float, ...], list[int]] = {}
    tolerance = 1e-6 * max(_size(drawing), 1.0)
    for j in sorted(set(drawing.actuated) | set(drawing.designers)):
        key = tuple(np.round(drawing.joints[j] / tolerance).tolist())
        at.setdefault(key, []).append(j)
    for joints in at.values():
        colour = "C3" if any(j in drawing.actuated for j in joints) else "C0"
        ax.text(*drawing.joints[joints[0]], "  " + ",".join(str(j + 1) for j in joints),
                fontsize="x-small", zorder=6, color=colour)


def _equal_axes(ax: Any, points: FloatArray) -> None:
    centre = (points.max(axis=0) + points.min(axis=0)) / 2
    half = max(float(np.ptp(points, axis=0).max()) / 2, 1.0)
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, strict=True):
        setter(c - half, c + half)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")


def plot_robot(drawing: RobotDrawing, title: str) -> Figure:
    """The robot at one configuration, its scheme's motors marked (module docstring)."""
    fig = Figure(figsize=(6.4, 6.0), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    _draw(ax, drawing)
    _equal_axes(ax, np.vstack([drawing.segments.reshape(-1, 3), drawing.joints,
                               drawing.meshes.reshape(-1, 3)]))
    if drawing.actuated or drawing.designers or drawing.outputs.size:
        ax.legend(loc="upper left", fontsize="small")
    ax.set_title(textwrap.fill(title, 70), fontsize="small")
    return fig


def _margin_colour(margin: float) -> tuple[float, float, float, float]:
    from matplotlib import colormaps

    return colormaps["viridis"](float(np.clip(margin / 0.2, 0.0, 1.0)))


def plot_motion(drawings: Sequence[RobotDrawing], margins: Sequence[float], title: str,
                frames: int = 5) -> Figure:
    """A strip of ``frames`` poses along a path, each coloured by the scheme's margin."""
    picks = evenly_picked(len(drawings), frames)
    fig = Figure(figsize=(3.2 * len(picks), 3.6), layout="constrained")
    points = np.vstack([d.segments.reshape(-1, 3) for d in drawings])
    for k, index in enumerate(picks):
        ax = fig.add_subplot(1, len(picks), k + 1, projection="3d")
        _draw(ax, drawings[index], colour=_margin_colour(margins[index]))
        _equal_axes(ax, points)
        ax.set_title(f"point {index}, margin {margins[index]:.3f}", fontsize="small")
    fig.suptitle(textwrap.fill(title, 120), fontsize="small")
    return fig


def evenly_picked(n_points: int, count: int) -> list[int]:
    """At most ``count`` point indices spread evenly over ``n_points``, both ends included."""
    picks = np.unique(np.linspace(0, n_points - 1, min(count, n_points)).round().astype(int))
    return [int(i) for i in picks]


def motion_gif(drawings: Sequence[RobotDrawing], margins: Sequence[float], title: str,
               fps: int = 8) -> bytes:
    """An animation (GIF bytes) of the poses along a path, coloured by the margin.

    At most :data:`MAX_GIF_FRAMES` poses, spread evenly along the path, both
    ends included (each frame costs about 0.1 s to draw).
    """
    from matplotlib.animation import FuncAnimation, PillowWriter

    fig = Figure(figsize=(4.8, 4.5))
    ax = fig.add_subplot(projection="3d")
    points = np.vstack([d.segments.reshape(-1, 3) for d in drawings])

    def frame(index: int) -> None:
        ax.cla()
        _draw(ax, drawings[index], colour=_margin_colour(margins[index]))
        _equal_axes(ax, points)
        ax.set_title(f"{textwrap.fill(title, 60)}\npoint {index}, margin {margins[index]:.3f}",
                     fontsize="x-small")

    animation = FuncAnimation(fig, frame, frames=evenly_picked(len(drawings), MAX_GIF_FRAMES))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "motion.gif"
        animation.save(str(path), writer=PillowWriter(fps=fps), dpi=80)
        return path.read_bytes()

