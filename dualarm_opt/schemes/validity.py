"""Mobility with dependent constraints, the output's mobility, idle motions, and validity.

At a closed configuration of a tree with loops
(:class:`~dualarm_opt.mechanism.tree.model.TreeMechanism`) the joint
velocities are those with ``K qdot = 0``: with N an orthonormal basis of the
null space of the scaled closure matrix K (n joints), every motion is
``qdot = N x``. Loops may repeat constraints (a planar loop closed in 6D,
three parallelograms of a Delta), so the **mobility** is
``m = n - rank K``, not ``n`` minus the rows. The output frame moves by
``J_out N x``: the **output mobility** is ``r = rank(J_out N)`` and the
**idle motions**, those that leave the output still (a rod turning about its
own axis), number ``m - r``.

Which actuated sets A are valid, as linear algebra (docs/screws.md derives it):

- mode ``all`` (the paper's criterion): with A locked nothing moves, so
  ``N_A x = 0`` only for ``x = 0``: ``N_A`` (m rows of N, one per actuator) is
  invertible. The valid sets are the bases of the linear matroid of the rows
  of N.
- mode ``output``: with A locked the output cannot move, idle motions
  allowed. With ``V_r`` an orthonormal basis of the row space of ``J_out N``
  and ``V_i`` of its null space (the idle motions), a joint idle motions
  move (``N_j V_i`` nonzero) cannot be in A: locking it would lock an idle
  motion, and r actuators cannot then hold the r output motions. The others
  have rows ``N_j = (N_j V_r) V_r^T``; A of r of them is valid when
  ``N_A V_r`` is invertible, since then ``N_A x = 0`` forces ``V_r^T x = 0``,
  an idle motion. The valid sets are the bases of the linear matroid of the
  rows ``N V_r``, the idle-moved joints' rows set to 0 (never in a basis).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.schemes.enumeration import DecisionGap
from dualarm_opt.schemes.matroid import LinearMatroid, null_space_matroid, rank_gap
from dualarm_opt.schemes.screws import DEFAULT_RTOL

#: The validity modes (module docstring).
MODES = ("all", "output")
Mode = Literal["all", "output"]


@dataclass(frozen=True)
class MobilityAnalysis:
    """The closure's ranks at one configuration of a tree (module docstring).

    Attributes
    ----------
    closure_rows
        Rows of K: 6 per ``6d`` loop, 3 per ``3d`` loop.
    closure_rank
        Rank of the scaled K.
    rank_gap
        How clearly that rank was decided (singular values over the largest).
    mobility
        Joints minus the rank: the motions the loops allow.
    output_frame
        The output frame, or None.
    output_mobility
        Rank of ``J_out N``: the motions of the output (None without an output frame).
    output_gap
        How clearly that rank was decided (None without an output frame).
    idle_moved
        The joints some idle motion moves (0-based), which ``output`` mode
        leaves passive.
    null_space
        N, (n, mobility), orthonormal columns (dimensionless).
    output_basis
        ``V_r``, (mobility, output_mobility): the row space of ``J_out N``
        (None without an output frame).
    output_map
        ``J_out N``, (6 per output frame, mobility): the output's scaled
        twist per motion (None without an output frame).
    configuration
        The configuration [rad, or mm for a prismatic joint].
    rtol
        The relative tolerance of every rank decision.
    """

    closure_rows: int
    closure_rank: int
    rank_gap: DecisionGap
    mobility: int
    output_frame: str | None
    output_mobility: int | None
    output_gap: DecisionGap | None
    idle_moved: tuple[int, ...]
    null_space: FloatArray
    output_basis: FloatArray | None
    output_map: FloatArray | None
    configuration: FloatArray
    rtol: float

    @property
    def idle(self) -> int | None:
        """Idle motions: the mobility less the output mobility (None without an output frame)."""
        return None if self.output_mobility is None else self.mobility - self.output_mobility

    @property
    def default_mode(self) -> Mode:
        """``output`` with an output frame, else ``all``."""
        return "all" if self.output_frame is None else "output"

    def actuators(self, mode: Mode) -> int:
        """How many actuators a valid scheme has in ``mode``."""
        if mode == "all":
            return self.mobility
        if self.output_mobility is None:
            raise InvalidParameterError("mode 'output' needs an output frame", parameter="mode")
        return self.output_mobility

    def matroid(self, mode: Mode, actuatable: tuple[int, ...] | None = None) -> LinearMatroid:
        """The linear matroid whose bases are the valid actuated sets in ``mode``.

        ``actuatable``: the joints a motor may go on (the others' rows set to 0).
        """
        if mode not in MODES:
            raise InvalidParameterError(f"mode must be one of {', '.join(MODES)}, got {mode!r}",
                                        parameter="mode")
        self.actuators(mode)
        basis = self.output_basis
        rows = np.array(self.null_space if mode == "all" or basis is None
                        else self.null_space @ basis)
        if mode == "output":
            rows[list(self.idle_moved)] = 0.0
        if actuatable is not None:
            keep = np.zeros(rows.shape[0], dtype=bool)
            keep[list(actuatable)] = True
            rows[~keep] = 0.0
        return LinearMatroid(rows, self.rtol, self.rank_gap if mode == "all" else (
            self.output_gap or self.rank_gap))

    def transmissions(self, mode: Mode, sets: ArrayLike) -> FloatArray:
        """Each actuated set's transmission (m,) for sets (m, a), dimensionless; 0 where singular.

        A valid set A maps its actuated rates to the output's twist by
        ``G_A = M R_A^-1``, with ``R_A`` its rows of the mode's matroid and
        ``M`` the output map in the same coordinates (``J_out N``, or
        ``J_out N V_r`` in mode ``output``). The transmission is the
        ``r``-th singular value of ``G_A`` (``r`` the output mobility): the
        least output speed per unit of actuated speed, lengths over the
        characteristic length, as the limbs' statics define it
        (:class:`~dualarm_opt.physics.statics.SchemeStatics`). A set whose
        rows' smallest singular value is at most ``rtol`` gets 0.
        """
        if self.output_map is None or self.output_basis is None or self.output_mobility is None:
            raise InvalidParameterError("a transmission needs an output frame",
                                        parameter="output_frame")
        index = np.asarray(sets, dtype=np.intp)
        matroid = self.matroid(mode)
        if index.ndim != 2 or index.shape[1] != matroid.rank:
            raise InvalidParameterError(f"sets need shape (m, {matroid.rank}), got {index.shape}",
                                        parameter="sets")
        if not self.output_mobility or not index.shape[0]:
            return np.zeros(index.shape[0])
        rows = matroid.rows[index]  # (m, a, a)
        singular = matroid.smallest_singular_values(index) <= self.rtol
        rows[singular] = np.eye(rows.shape[1])
        out = self.output_map if mode == "all" else self.output_map @ self.output_basis
        maps = np.linalg.solve(rows.transpose(0, 2, 1), out.T[None]).transpose(0, 2, 1)
        values = np.linalg.svd(maps, compute_uv=False)[:, self.output_mobility - 1]
        return np.where(singular, 0.0, values)


def analyse_mobility(tree: TreeMechanism, configuration: ArrayLike,
                     rtol: float = DEFAULT_RTOL) -> MobilityAnalysis:
    """The mobility, output mobility and idle motions of ``tree`` at a closed ``configuration``.

    The ranks are decided on the scaled matrices (every length over the
    tree's characteristic length, :func:`~dualarm_opt.schemes.screws.scale_twists`),
    relative to their largest singular value, with the enumeration's tolerance.
    """
    q = tree.check_configuration(configuration, "configuration")
    k = tree.scaled_closure_matrix(q)
    if k.shape[0]:
        matroid = null_space_matroid(k, rtol)
        null, gap = matroid.rows, matroid.gap
    else:  # no loop: a tree moves freely
        null, gap = np.eye(tree.n_joints), DecisionGap(0.0, None, rtol)
    rank = tree.n_joints - null.shape[1]
    out = tree.scaled_output_jacobian(q)
    output_mobility = output_gap = basis = output_map = None
    idle_moved: tuple[int, ...] = ()
    if out is not None and not null.shape[1]:  # immobile: the output stays still
        output_mobility, output_gap, basis = 0, DecisionGap(0.0, None, rtol), np.zeros((0, 0))
        output_map = np.zeros((out.shape[0], 0))
    elif out is not None:
        output_map = out @ null
        _, s, vt = np.linalg.svd(output_map, full_matrices=True)
        output_mobility, output_gap = rank_gap(s, rtol)
        basis = np.ascontiguousarray(vt[:output_mobility].T)
        idle = vt[output_mobility:].T
        moved = np.linalg.norm(null @ idle, axis=1) > rtol
        idle_moved = tuple(int(j) for j in np.flatnonzero(moved))
    return MobilityAnalysis(k.shape[0], rank, gap, null.shape[1], tree.output_frame,
                            output_mobility, output_gap, idle_moved, null, basis, output_map, q,
                            rtol)
