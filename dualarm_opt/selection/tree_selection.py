"""Selection on a tree with loops: its candidate schemes ranked along an output path.

The candidates are the best valid schemes by score in the mode
(:func:`~dualarm_opt.schemes.tree_schemes.rank_tree_schemes`), with the
designers' motors where the file names them and they are valid. Along the
path's configurations, per candidate:

- **Q** (the paper's criterion, eq. 15): the actuated joints' acceleration
  variances summed [rad^2/s^4, mm^2/s^4], the accelerations by the paper's
  forward differences (eq. 14, :func:`~dualarm_opt.physics.motion.joint_motion`)
  as the limbs' selection takes them;
- **peak loads**: the largest motor torque [N m] and force [N] along the path
  (:func:`~dualarm_opt.physics.tree_dynamics.actuator_forces` of the tree's
  inverse dynamics with the payload);
- **margin**: the smallest actuation margin along the path (0 to 1: the
  smallest singular value of the scheme's rows of the validity matroid,
  :func:`path_actuation`);
- **transmission**, with an output frame: the smallest along the path of
  the least output speed per unit of actuated speed
  (:meth:`~dualarm_opt.schemes.validity.MobilityAnalysis.transmissions`).

The ranking is by Q, the smallest first, as the paper ranks, and the Pareto
set of Q, the peak loads and the margin is marked; a candidate
whose margin falls below :data:`~dualarm_opt.physics.singularity.NEAR_SINGULARITY_MARGIN`
somewhere on the path, or which crosses an actuation singularity between two
points (:func:`path_actuation`), comes last (its forces are unbounded near
there).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.physics.dynamics import Motors, path_rates
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.physics.singularity import NEAR_SINGULARITY_MARGIN
from dualarm_opt.physics.tree_dynamics import (
    TreeDynamics,
    actuator_forces,
    closure_matrices_si,
)
from dualarm_opt.schemes import Mode, TreeSchemes, analyse_mobility
from dualarm_opt.selection.pareto import pareto_set
from dualarm_opt.trajectory import Trajectory

#: The criteria of the Pareto set, as the limbs' selection names them.
PARETO_CRITERIA = ("q_paper", "peak_torque", "peak_force", "singularity_margin")


@dataclass(frozen=True)
class TreeCandidate:
    """One candidate scheme's figures along the path.

    Attributes
    ----------
    joints
        The actuated joints, 0-based.
    designers
        Whether these are the designers' motors.
    q_index
        Q: the actuated joints' acceleration variances summed [rad^2/s^4, mm^2/s^4].
    peak_torque_nm, peak_force_n
        The largest motor torque [N m] and prismatic force [N] (0 without one).
    min_margin
        The smallest actuation margin along the path (dimensionless).
    margins
        The actuation margin at every point of the path (m,).
    motor_peaks, motor_rms
        Each motor's largest and root-mean-square force along the path (k,),
        in the order of ``joints`` [N m, or N for a prismatic joint].
    transmissions
        The transmission at every point (m,), dimensionless; None without
        an output frame.
    crossings
        The steps ``k`` of the path (from point k to k + 1) over which the
        scheme crosses an actuation singularity (:func:`path_actuation`).
    imbalance
        The largest load the idle motions would carry, relative (0 in mode ``all``).
    pareto
        Whether no other candidate is at least as good on Q, both peak loads
        and the margin, and better on one (:func:`~dualarm_opt.selection.pareto.pareto_set`).
    """

    joints: tuple[int, ...]
    designers: bool
    q_index: float
    peak_torque_nm: float
    peak_force_n: float
    min_margin: float
    imbalance: float
    margins: FloatArray
    motor_peaks: FloatArray
    motor_rms: FloatArray
    transmissions: FloatArray | None = None
    crossings: tuple[int, ...] = ()
    pareto: bool = False

    @property
    def bounded(self) -> bool:
        """Whether the margin stays above the near-singularity threshold, never crossing zero."""
        return self.min_margin >= NEAR_SINGULARITY_MARGIN and not self.crossings

    @property
    def criteria(self) -> list[float]:
        """Q, the peak torque and force and the margin: the figures of :data:`PARETO_CRITERIA`."""
        return [self.q_index, self.peak_torque_nm, self.peak_force_n, self.min_margin]

    @property
    def min_transmission(self) -> float | None:
        """The smallest transmission along the path (None without an output frame)."""
        return None if self.transmissions is None else float(self.transmissions.min())


@dataclass(frozen=True)
class PathActuation:
    """Every candidate's actuation margin and transmission at every point of a path.

    Attributes
    ----------
    margins
        (candidates, m), dimensionless: the smallest singular value of each
        candidate's rows of the mode's matroid.
    transmissions
        (candidates, m), dimensionless; None without an output frame
        (:meth:`~dualarm_opt.schemes.validity.MobilityAnalysis.transmissions`).
    crossings
        Per candidate, the steps ``k`` (point k to k + 1) over which the
        determinant of its rows changes sign: it crosses an actuation
        singularity between the two points, whatever their margins.
    """

    margins: FloatArray
    transmissions: FloatArray | None
    crossings: tuple[tuple[int, ...], ...]


def path_actuation(tree: TreeMechanism, q: FloatArray, candidates: Sequence[tuple[int, ...]],
                   mode: Mode) -> PathActuation:
    """Every candidate's margin, transmission and crossings along the path.

    One analysis per point serves every candidate. For the crossings, each
    point's matroid rows (n, r) are turned onto the previous point's by the
    orthogonal Procrustes rotation, so that a set's determinant moves
    continuously along the path (as the limbs' oriented null basis does,
    :func:`~dualarm_opt.physics.singularity.oriented_null_basis`, for a
    closure of any rank); a change of its sign between two points is a
    crossing. Where the rank changes, no crossing is counted over that step.
    """
    with_output = bool(tree.output_frames)
    if not candidates:
        empty = np.zeros((0, len(q)))
        return PathActuation(empty, empty if with_output else None, ())
    sets = [list(c) for c in candidates]
    margins, transmissions, signs = [], [], []
    previous: FloatArray | None = None
    for qi in q:
        analysis = analyse_mobility(tree, qi)
        matroid = analysis.matroid(mode)
        margins.append(matroid.smallest_singular_values(sets))
        if with_output:
            transmissions.append(analysis.transmissions(mode, sets))
        rows = _aligned(matroid.rows, previous)
        signs.append(np.sign(np.linalg.det(rows[np.asarray(sets)])) if rows.shape[1] == len(
            sets[0]) else np.zeros(len(sets)))
        previous = rows
    flips = np.array(signs[:-1]) * np.array(signs[1:]) < 0  # (m - 1, candidates)
    return PathActuation(np.asarray(np.array(margins).T, dtype=float),
                         np.array(transmissions).T if with_output else None,
                         tuple(tuple(int(k) for k in np.flatnonzero(flips[:, i]))
                               for i in range(len(sets))))


def _aligned(rows: FloatArray, previous: FloatArray | None) -> FloatArray:
    """``rows`` (n, r) times the orthogonal matrix that brings them closest to ``previous``."""
    if previous is None or previous.shape != rows.shape or not rows.size:
        return rows
    u, _, vt = np.linalg.svd(rows.T @ previous)
    return np.asarray(rows @ (u @ vt))


def q_indices(q: FloatArray, trajectory: Trajectory,
              candidates: Sequence[tuple[int, ...]]) -> FloatArray:
    """Each candidate's Q along the path ``q`` (m, n) [rad²/s⁴, mm²/s⁴] (module docstring)."""
    variances = joint_motion(q, trajectory).acceleration_variance
    return np.array([float(np.sum(variances[list(c)])) for c in candidates])


@dataclass(frozen=True)
class LoadCase:
    """What the motors carry along the path besides the links.

    Attributes
    ----------
    payload_kg
        A point mass at the first output frame's origin [kg].
    motors
        Each scheme's motors: a point mass at every actuated joint and a
        rotor inertia (:meth:`~dualarm_opt.physics.tree_dynamics.TreeDynamics.scheme_forces`).
    """

    payload_kg: float = 0.0
    motors: Motors = field(default_factory=Motors)


def evaluate_candidates(tree: TreeMechanism, q: FloatArray, trajectory: Trajectory,
                        candidates: Sequence[tuple[int, ...]], designers: tuple[int, ...] | None,
                        mode: Mode, loads: LoadCase | None = None) -> list[TreeCandidate]:
    """Every candidate's figures along the path ``q`` (m, n) of ``trajectory``, ranked.

    See the module docstring. The dynamics take the rates at the path's
    points (:func:`~dualarm_opt.physics.dynamics.path_rates`); the forces are the
    tree's inverse dynamics with the payload, and with each candidate's
    own motors when they have mass or inertia (default: no payload, no motors).
    """
    loads = loads or LoadCase()
    qd, qdd = path_rates(q, trajectory.times_s)
    q_values = q_indices(q, trajectory, candidates)
    actuation = path_actuation(tree, q, candidates, mode)
    dynamics = TreeDynamics(tree)
    payload = np.zeros(13)
    payload[0] = loads.payload_kg
    with_motors = bool(loads.motors.mass_kg or loads.motors.rotor_inertia_kg_m2)
    shared = None if with_motors else dynamics.joint_forces(q, qd, qdd, payload)
    closures = closure_matrices_si(tree, q)  # every candidate's loads solve with them
    out = []
    for i, (joints, margin) in enumerate(zip(candidates, actuation.margins, strict=True)):
        forces = shared if shared is not None else dynamics.scheme_forces(
            q, qd, qdd, payload, joints, loads.motors)
        motor_loads = actuator_forces(tree, joints, q, forces, closures)
        prismatic = tree.prismatic[list(joints)]
        peaks = motor_loads.peak
        out.append(TreeCandidate(
            joints, joints == designers, float(q_values[i]),
            float(peaks[~prismatic].max(initial=0.0)), float(peaks[prismatic].max(initial=0.0)),
            float(margin.min()), float(motor_loads.imbalance.max()), margin, peaks,
            motor_loads.rms, None if actuation.transmissions is None
            else actuation.transmissions[i], actuation.crossings[i]))
    values = [c.criteria for c in out]
    front = set(pareto_set(values, PARETO_CRITERIA).tolist()) if out else set()
    out = [replace(c, pareto=i in front) for i, c in enumerate(out)]
    return sorted(out, key=lambda c: (not c.bounded, c.q_index))


def rank_on_path(tree: TreeMechanism, ranked: TreeSchemes, q: FloatArray, trajectory: Trajectory,
                 loads: LoadCase | None = None) -> list[TreeCandidate]:
    """The ranked schemes, and the designers' motors where valid, ranked along the path.

    The designers' motors join only where they keep the ranking's actuators
    per group (``per_group``). See :func:`evaluate_candidates`; the mode is
    the ranking's.
    """
    candidates = list(ranked.schemes)
    designers = ranked.designers
    chosen = designers.joints if designers is not None and designers.valid else None
    if chosen is not None and ranked.per_group is not None:
        counts = [sum(tree.groups[j] == g for j in chosen) for g in dict.fromkeys(tree.groups)]
        chosen = chosen if tuple(counts) == tuple(ranked.per_group) else None
    if chosen is not None and chosen not in candidates:
        candidates.append(chosen)
    return evaluate_candidates(tree, q, trajectory, candidates, chosen, ranked.mode, loads)
