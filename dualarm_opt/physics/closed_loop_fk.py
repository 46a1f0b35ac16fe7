"""Forward kinematics of a closed chain from its motors: where the tree is when they are set.

Given a scheme's actuated joints and their values at each point of a path,
:func:`forward_kinematics` finds every other joint by Newton's method on the
closure residual (:meth:`~dualarm_opt.mechanism.tree.model.TreeMechanism.closure_residual`)
with the actuated joints held, from the previous point's configuration, so
that a path stays in one assembly mode. Steps are least-norm in the passive
joints (an idle motion, which the motors do not set, stays where it was) and
damped where the residual would not fall, as the closed-loop IK's.

Before each point the scheme's actuation margin at the previous one (the
start, first) is checked: the smallest
singular value of its rows of the validity matroid
(:meth:`~dualarm_opt.schemes.validity.MobilityAnalysis.matroid`), 1 for a
perfectly conditioned scheme, 0 at an actuation singularity, where the motors
no longer set the output (or, in mode ``all``, the mechanism). Below
:data:`~dualarm_opt.physics.singularity.NEAR_SINGULARITY_MARGIN` (the
selection's threshold) the point is refused, naming it and the margin.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import ForwardKinematicsError, InvalidInputError
from dualarm_opt.kinematics.damped_newton import NewtonSettings, damped_newton
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.physics.singularity import NEAR_SINGULARITY_MARGIN
from dualarm_opt.schemes import Mode, analyse_mobility

#: A point is solved when the closure residual's norm is below 1e-14 (dimensionless), within
#: 50 damped Newton steps in the passive joints.
FK_SETTINGS = NewtonSettings(max_steps=50, tol=1e-14)


@dataclass(frozen=True)
class ForwardKinematics:
    """The configurations a scheme's motor values set, and the output frames' poses.

    Attributes
    ----------
    q
        Every independent joint at every point (m, n) [rad, or mm for a prismatic joint].
    output_poses
        Every output frame's pose at every point (m, frames, 4, 4) [mm].
    closure_residual
        The closure residual's norm at every point (m,), dimensionless.
    margins
        The scheme's actuation margin at every point (m,), dimensionless.
    iterations
        Newton steps at every point (m,).
    """

    q: FloatArray
    output_poses: FloatArray
    closure_residual: FloatArray
    margins: FloatArray
    iterations: np.ndarray[Any, np.dtype[np.int64]]


def actuation_margin(tree: TreeMechanism, q: FloatArray, actuated: Sequence[int],
                     mode: Mode) -> float:
    """The scheme's margin at a closed ``q``: its rows' smallest singular value (0 to 1)."""
    matroid = analyse_mobility(tree, q).matroid(mode)
    if len(actuated) != matroid.rank:
        return 0.0
    return float(matroid.smallest_singular_values([list(actuated)])[0])


def forward_kinematics(tree: TreeMechanism, actuated: Sequence[int], values: ArrayLike,
                       start: ArrayLike, mode: Mode = "output") -> ForwardKinematics:
    """The configurations where the motors ``actuated`` (0-based) take ``values`` (m, k).

    Parameters
    ----------
    tree
        The mechanism.
    actuated
        The scheme's actuated joints, 0-based.
    values
        Their values at each point (m, k) [rad, or mm for a prismatic joint].
    start
        A closed configuration near the first point: the assembly mode [rad, or mm].
    mode
        The validity mode whose margin is checked (``output`` needs an output frame).

    Raises
    ------
    ~dualarm_opt.exceptions.ForwardKinematicsError
        At the first point whose margin is below the selection's threshold, or
        where the loops do not close (the message names the point).
    """
    chosen = sorted({int(j) for j in actuated})
    if len(chosen) != len(actuated) or not all(0 <= j < tree.n_joints for j in chosen):
        raise InvalidInputError(f"actuated: distinct joints 0-{tree.n_joints - 1} are needed, "
                                f"got {list(actuated)}", parameter="actuated")
    targets = as_array(values, (-1, len(chosen)), "values")
    needed = analyse_mobility(tree, start).actuators(mode)
    if len(chosen) != needed:
        raise InvalidInputError(f"actuated: a scheme of {tree.name} in mode {mode!r} has "
                                f"{needed} motors, got {len(chosen)}", parameter="actuated")
    q = tree.check_configuration(start, "start").copy()
    passive = np.setdiff1d(np.arange(tree.n_joints), chosen)
    units = np.where(tree.prismatic, tree.characteristic_length_mm, 1.0)
    order = np.argsort(np.asarray(actuated))  # values follow the order given
    rows, poses, residuals, margins, steps = [], [], [], [], []
    margin = actuation_margin(tree, q, chosen, mode)  # then each solved point's, once
    for index, value in enumerate(targets):
        if margin < NEAR_SINGULARITY_MARGIN:
            raise ForwardKinematicsError(f"near an actuation singularity: margin {margin:.2e} "
                                         f"< {NEAR_SINGULARITY_MARGIN:g}", index)
        q[chosen] = value[order]
        run = damped_newton(tree.closure_residual, q, FK_SETTINGS, units=units,
                            lower=tree.lower_limits, upper=tree.upper_limits, free=passive)
        q, norm, count = run.q, run.norm, run.steps
        if norm >= 1e-12:
            raise ForwardKinematicsError(f"the loops do not close with the motors there "
                                         f"(residual {norm:.2e})", index)
        frames = tree.loop_frame_poses(q)
        rows.append(q.copy())
        poses.append([frames[f] for f in tree.output_frames])
        residuals.append(norm)
        margin = actuation_margin(tree, q, chosen, mode)
        margins.append(margin)
        steps.append(count)
    return ForwardKinematics(np.array(rows), np.array(poses).reshape(len(rows), -1, 4, 4),
                             np.array(residuals), np.array(margins), np.array(steps))
