"""Selection on a tree with loops: its candidate schemes ranked along an output path.

The candidates are the best valid schemes by score in the mode
(:func:`~dualarm_opt.schemes.tree_schemes.rank_tree_schemes`), with the
designers' motors where the file names them and they are valid. Along the
path's configurations, per candidate:

- **Q** (the paper's criterion, eq. 15): the actuated joints' acceleration
  variances summed [rad^2/s^4, mm^2/s^4];
- **peak loads**: the largest motor torque [N m] and force [N] along the path
  (:func:`~dualarm_opt.physics.tree_dynamics.actuator_forces` of the tree's
  inverse dynamics with the payload);
- **margin**: the smallest actuation margin along the path (0 to 1: the
  smallest singular value of the scheme's rows of the validity matroid,
  :func:`path_margins`).

The ranking is by Q, the smallest first, as the paper ranks, and the Pareto
set of the four figures is marked; a candidate
whose margin falls below :data:`~dualarm_opt.physics.singularity.NEAR_SINGULARITY_MARGIN`
somewhere on the path comes last (its forces are unbounded near there).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.physics.motion import acceleration_variance
from dualarm_opt.physics.singularity import NEAR_SINGULARITY_MARGIN
from dualarm_opt.physics.tree_dynamics import actuator_forces
from dualarm_opt.schemes import Mode, analyse_mobility
from dualarm_opt.selection.pareto import pareto_set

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
    pareto: bool = False

    @property
    def bounded(self) -> bool:
        """Whether the margin stays above the near-singularity threshold on the path."""
        return self.min_margin >= NEAR_SINGULARITY_MARGIN


def path_margins(tree: TreeMechanism, q: FloatArray, candidates: Sequence[tuple[int, ...]],
                 mode: Mode) -> FloatArray:
    """Every candidate's actuation margin at every point (candidates, m), dimensionless.

    One null-space analysis per point serves every candidate (their rows'
    smallest singular values of the mode's matroid, batched).
    """
    if not candidates:
        return np.zeros((0, len(q)))
    rows = [analyse_mobility(tree, qi).matroid(mode).smallest_singular_values(
        [list(c) for c in candidates]) for qi in q]
    return np.asarray(np.array(rows).T, dtype=float)


def evaluate_candidates(tree: TreeMechanism, q: FloatArray, qdd: FloatArray,
                        joint_forces: FloatArray, candidates: Sequence[tuple[int, ...]],
                        designers: tuple[int, ...] | None, mode: Mode) -> list[TreeCandidate]:
    """Every candidate's figures along the path, ranked (module docstring).

    ``q`` and ``qdd`` (m, n) are the path's configurations and accelerations,
    ``joint_forces`` (m, n) the tree's inverse dynamics along it.
    """
    variances = acceleration_variance(qdd)
    margins = path_margins(tree, q, candidates, mode)
    out = []
    for joints, margin in zip(candidates, margins, strict=True):
        loads = actuator_forces(tree, joints, q, joint_forces)
        prismatic = tree.prismatic[list(joints)]
        peaks = loads.peak
        out.append(TreeCandidate(
            joints, joints == designers, float(np.sum(variances[list(joints)])),
            float(peaks[~prismatic].max(initial=0.0)), float(peaks[prismatic].max(initial=0.0)),
            float(margin.min()), float(loads.imbalance.max()), margin))
    values = [[c.q_index, c.peak_torque_nm, c.peak_force_n, c.min_margin] for c in out]
    front = set(pareto_set(values, PARETO_CRITERIA).tolist()) if out else set()
    out = [replace(c, pareto=i in front) for i, c in enumerate(out)]
    return sorted(out, key=lambda c: (not c.bounded, c.q_index))
