"""Assembly: a configuration that closes every loop of a tree, found from the file's pose.

A robot file gives its tree open: the URDF's pose (every joint at 0) leaves
the loop frames apart. :func:`assemble` closes them by Levenberg-Marquardt
on the scaled closure residual
(:meth:`~dualarm_opt.mechanism.tree.model.TreeMechanism.closure_residual`),
each step the least-norm one ``dq = -J^T (J J^T + lambda I)^+ r`` (by SVD:
loops whose constraints repeat each other make ``J J^T`` singular) in the
joints' units counted per the characteristic length, at most
:data:`MAX_STEP` long, so the assembly moves the joints little from the
file's pose; the damping shrinks as the residual falls, so the last steps
are Gauss-Newton's and converge quadratically. Every step is clipped into
the joint limits, and a continuous joint's angle is given in [-pi, pi).
Deterministic: from the file's pose, then, if that stalls, from seeded
perturbations of it, the first that closes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_int, seed_tuple
from dualarm_opt.exceptions import DualArmOptError
from dualarm_opt.kinematics.damped_newton import NewtonResult, NewtonSettings, damped_newton
from dualarm_opt.mechanism.closure import CLOSURE_TOL_MM, CLOSURE_TOL_RAD
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.rotations import rotation_angles

#: Iterations of one Levenberg-Marquardt run.
MAX_ITERATIONS = 200
#: A run stops once the scaled residual's norm is below this (about 1e-10 mm for L = 1 m).
RESIDUAL_TOL = 1e-13
#: The longest step [rad, or per characteristic length for a prismatic joint].
MAX_STEP = 0.5
#: The perturbations of the restarts [rad, or per characteristic length for a prismatic joint].
RESTART_SPREAD = 0.3


@dataclass(frozen=True)
class LoopGaps:
    """How far apart each loop's frames are.

    Attributes
    ----------
    gap_mm
        Per loop, the distance between the two frames' origins [mm].
    angle_rad
        Per loop, the angle between their orientations [rad]; 0 for a ``3d``
        loop, which leaves it free.
    """

    gap_mm: tuple[float, ...]
    angle_rad: tuple[float, ...]

    @property
    def closed(self) -> bool:
        """Whether every loop closes within the library's tolerances (1e-3 mm, 1e-6 rad)."""
        return all(g <= CLOSURE_TOL_MM for g in self.gap_mm) and all(
            a <= CLOSURE_TOL_RAD for a in self.angle_rad)

    @property
    def worst_mm(self) -> float:
        """The largest distance [mm] (0 without loops)."""
        return max(self.gap_mm, default=0.0)

    @property
    def worst_rad(self) -> float:
        """The largest angle [rad] (0 without loops)."""
        return max(self.angle_rad, default=0.0)


@dataclass(frozen=True)
class Assembly:
    """A closing configuration of a tree and how it was found.

    Attributes
    ----------
    configuration
        Every independent joint [rad, or mm for a prismatic joint], within its limits.
    start_gaps
        The loops' gaps at the file's pose, before the assembly.
    gaps
        The loops' gaps at ``configuration``.
    iterations
        Levenberg-Marquardt steps, over every run.
    restarts
        Runs from a perturbed start (0: the file's pose closed).
    seed
        The seed of the perturbations.
    """

    configuration: FloatArray
    start_gaps: LoopGaps
    gaps: LoopGaps
    iterations: int
    restarts: int
    seed: int


class AssemblyError(DualArmOptError):
    """No configuration closing the loops was found.

    Parameters
    ----------
    message
        What failed, with the smallest gap reached.
    gaps
        The loops' gaps at the best configuration reached.
    """

    def __init__(self, message: str, gaps: LoopGaps) -> None:
        super().__init__(message)
        self.gaps = gaps


def loop_gaps(tree: TreeMechanism, q: ArrayLike) -> LoopGaps:
    """The distance [mm] and angle [rad] between each loop's frames at ``q``."""
    poses = tree.loop_frame_poses(q)
    gaps, angles = [], []
    for loop in tree.loops:
        a, b = poses[loop.frame_a], poses[loop.frame_b]
        gaps.append(float(np.linalg.norm(a[:3, 3] - b[:3, 3])))
        angles.append(float(rotation_angles(a[None, :3, :3], b[None, :3, :3])[0])
                      if loop.kind == "6d" else 0.0)
    return LoopGaps(tuple(gaps), tuple(angles))


def _units(tree: TreeMechanism) -> FloatArray:
    """Per joint, the unit its step is counted in: L for a prismatic joint, 1 rad otherwise."""
    return np.where(tree.prismatic, tree.characteristic_length_mm, 1.0)


def _wrapped(tree: TreeMechanism, q: FloatArray) -> FloatArray:
    """``q`` with every continuous joint's angle in [-pi, pi): the same configuration."""
    turning = np.array([j.kind == "continuous" for j in tree.joints], dtype=bool)
    out: FloatArray = q.copy()
    out[turning] = (q[turning] + np.pi) % (2 * np.pi) - np.pi
    return out


#: The assembly's iteration: a trust region of :data:`MAX_STEP`, 1e-3 added to the squared
#: singular values at first (down to 1e-15, up to 1e6).
SETTINGS = NewtonSettings(MAX_ITERATIONS, RESIDUAL_TOL, damping=1e-3, min_damping=1e-15,
                          max_damping=1e6, max_step=MAX_STEP, additive=True)


def _run(tree: TreeMechanism, start: FloatArray) -> NewtonResult:
    """One Levenberg-Marquardt run of the closure residual from ``start``."""
    return damped_newton(tree.closure_residual, start, SETTINGS, units=_units(tree),
                         lower=tree.lower_limits, upper=tree.upper_limits)


def assemble(tree: TreeMechanism, start: ArrayLike | None = None, *, seed: int = 0,
             restarts: int = 16) -> Assembly:
    """A configuration of ``tree`` closing every loop, near ``start`` (module docstring).

    Parameters
    ----------
    tree
        The mechanism.
    start
        Where to begin [rad, or mm]; default the file's pose
        (:attr:`~dualarm_opt.mechanism.tree.model.TreeMechanism.home_configuration`).
    seed
        Seeds the restarts' perturbations (the caller's random state is untouched).
    restarts
        Most runs from perturbed starts after the first.

    Raises
    ------
    AssemblyError
        When no run closes the loops within 1e-3 mm and 1e-6 rad; its message
        names the loop left widest open and the gap.
    """
    (seed,) = seed_tuple([seed], "seed")
    restarts = positive_int("restarts", restarts, minimum=0)
    q0 = tree.home_configuration if start is None else tree.check_configuration(start, "start")
    start_gaps = loop_gaps(tree, q0)
    rng = np.random.default_rng(seed)
    best: tuple[float, FloatArray] | None = None
    total = 0
    for attempt in range(restarts + 1):
        noise = RESTART_SPREAD * _units(tree) * rng.standard_normal(tree.n_joints)
        perturbed = q0 if attempt == 0 else q0 + noise
        run = _run(tree, perturbed)
        q, norm = run.q, run.norm
        total += run.steps
        q = _wrapped(tree, q)
        gaps = loop_gaps(tree, q)
        if gaps.closed:
            return Assembly(q, start_gaps, gaps, total, attempt, seed)
        if best is None or norm < best[0]:
            best = (norm, q)
    assert best is not None
    gaps = loop_gaps(tree, best[1])
    worst = int(np.argmax(np.array(gaps.gap_mm) / CLOSURE_TOL_MM
                          + np.array(gaps.angle_rad) / CLOSURE_TOL_RAD))
    loop = tree.loops[worst]
    raise AssemblyError(
        f"{tree.name}: the loops do not close from the file's pose ({restarts} restarts, seed "
        f"{seed}): loop {loop.name} ({loop.kind}) stays {gaps.gap_mm[worst]:.4g} mm and "
        f"{gaps.angle_rad[worst]:.3g} rad apart", gaps)
