"""The interface of a single-limb IK solver: the limb it solves, its results, the solver.

:func:`~dualarm_opt.solvers.trajectory_ik.solve_trajectory` drives these
solvers along a trajectory, every limb of a mechanism at every point.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array, as_rotations, checked_rotations
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.kinematics import BatchEvaluator, LimbKinematics, PoseProblem, pack_targets

#: Default acceptance tolerances of the exact solvers (ipopt, qp).
EXACT_POSITION_TOL_MM = 1e-10
EXACT_ORIENTATION_TOL_RAD = 1e-11


@dataclass(frozen=True)
class IKResult:
    """Result of one single-limb IK solve, the same for every solver.

    Attributes
    ----------
    q
        The limb's independent joints (n,) [rad] or [mm], always within the
        joint limits.
    position_error_mm
        ``|p(q) - p_target|`` on the true FK [mm].
    orientation_error_rad
        Geodesic angle between R(q) and R_target [rad].
    success
        The pose is reached: the position error and the true (geodesic)
        orientation error are both within the solver's tolerances.
    iterations
        Solver iterations.
    status
        Solver status text; it says so when the objective does not pin the
        orientation and the orientation was not reached.
    method
        The method that produced ``q`` (as :class:`RawSolution` says).
    solve_time_s
        Wall-clock time of the solve [s]; when several limbs are solved in one
        call (:meth:`IKSolver.solve_many`), this limb's equal share of it.
    """

    q: FloatArray
    position_error_mm: float
    orientation_error_rad: float
    success: bool
    iterations: int
    status: str
    method: str
    solve_time_s: float


@dataclass(frozen=True)
class RawSolution:
    """What a solver back-end returns before the common checks.

    There is no "converged" flag: success is decided on the true pose errors
    only, never on the back-end's own status (which goes into ``status``).
    ``method`` names the method that produced ``q``: ``"ipopt"``,
    ``"newton"`` (:mod:`~dualarm_opt.solvers.newton`), ``"restarts"`` (the
    restart search's find, :mod:`~dualarm_opt.solvers.restarts`), ``"pso"``,
    ``"qp"``, or a plugin solver's own name.
    """

    q: FloatArray
    iterations: int
    status: str
    method: str


class IKSolver(ABC):
    """Inverse kinematics of one limb, built once per limb model, solved many times.

    Subclasses implement ``_solve``; :meth:`solve` validates the input,
    times the call, measures the errors on the true FK and decides success.
    A back-end may also override ``_solve_many`` (several limbs in one
    problem) and ``_solve_sequence`` (a limb's targets in one call);
    callers reach them through :meth:`.solve_many`, :meth:`solve_raw` and
    :meth:`solve_sequence_raw`.

    Parameters
    ----------
    limb
        The limb's kinematics (a :class:`~dualarm_opt.mechanism.limb_model.LimbModel`),
        whose CasADi functions the solver uses.
    position_tol_mm, orientation_tol_rad
        Acceptance tolerances on the true pose error [mm], [rad].
    """

    #: Registry name of the solver.
    name: ClassVar[str]
    #: Whether a cold start searches beyond ``q_ref`` (see :meth:`.solve_many`).
    searches: ClassVar[bool] = False
    #: Whether its solution depends on a seed (a swarm): studies run it once per seed.
    stochastic: ClassVar[bool] = False
    default_position_tol_mm: ClassVar[float] = EXACT_POSITION_TOL_MM
    default_orientation_tol_rad: ClassVar[float] = EXACT_ORIENTATION_TOL_RAD

    def __init__(
        self,
        limb: LimbKinematics,
        *,
        position_tol_mm: float | None = None,
        orientation_tol_rad: float | None = None,
    ) -> None:
        if not isinstance(limb, LimbKinematics):
            raise InvalidParameterError(
                f"limb must be a LimbModel (or another LimbKinematics), got {type(limb).__name__}"
            )
        #: The limb's kinematics.
        self.limb = limb
        #: Its pose problem, which the back-ends solve.
        self.problem = PoseProblem(limb)
        self._error_batches: dict[int, BatchEvaluator] = {}  # the pose errors of m solutions
        self.position_tol_mm = positive_float(
            "position_tol_mm",
            self.default_position_tol_mm if position_tol_mm is None else position_tol_mm,
        )
        if orientation_tol_rad is None:
            orientation_tol_rad = self.default_orientation_tol_rad
        self.orientation_tol_rad = positive_float("orientation_tol_rad", orientation_tol_rad)

    @property
    def pins_orientation(self) -> bool:
        """Whether the objective constrains the full orientation.

        When it does not (the paper's PSO objective), a trajectory solve fails
        only on the position error, and results that miss the orientation are
        reported as such (``success`` False, the status says why).
        """
        return True

    @abstractmethod
    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        """Solve for one limb; ``q_ref`` lies within the limits."""

    def options(self) -> dict[str, Any]:
        """The solver's settings, for reports."""
        return {"position_tol_mm": self.position_tol_mm,
                "orientation_tol_rad": self.orientation_tol_rad}

    def _solve_many(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int], *, cold: bool = False,
    ) -> tuple[list[RawSolution], float]:
        """Solve several independent limbs; return the solutions and the time [s].

        The default solves one limb after the other; a back-end may solve them in
        one problem. The time is shared equally between the limbs in the results.
        ``cold`` says that ``q_refs`` are no warm starts (a single pose, or a
        trajectory's first point): a back-end may then search further (the
        default ignores it).
        """
        start = time.perf_counter()
        raws = [
            self._solve(p, r, q, seed=s)
            for p, r, q, s in zip(positions_mm, rotations, q_refs, seeds, strict=True)
        ]
        return raws, time.perf_counter() - start

    def _solve_sequence(self, positions_mm: FloatArray, rotations: FloatArray,
                        q_start: FloatArray) -> tuple[list[RawSolution], float] | None:
        """Solve one limb's targets (m, ...) in order, each warm-started from the previous one.

        A back-end that can follow a sequence faster than the point-by-point
        driver (a closed form) returns the solutions and the time [s]; the
        default None leaves the points to
        :func:`~dualarm_opt.solvers.trajectory_ik.solve_trajectory`'s loop.
        ``q_start`` is the reference of the first target.
        """
        return None

    def solve_raw(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int], *, cold: bool = False,
    ) -> tuple[list[RawSolution], float]:
        """The back-end's solutions of ``k`` limbs, unchecked, and the time [s] they took.

        For a caller that checks many solutions at once with :meth:`clip`,
        :meth:`pose_errors` and :meth:`result` (a trajectory solve): the
        inputs are taken as they are, already valid, and the solutions are
        neither clipped nor measured. :meth:`.solve_many` is the checked form.

        Parameters
        ----------
        positions_mm, rotations
            Target positions (k, 3) [mm] and rotations (k, 3, 3).
        q_refs
            Reference configurations (k, n), within the joint limits.
        seeds
            One non-negative seed per limb.
        cold
            The references are no warm starts: a back-end may search further.
        """
        return self._solve_many(positions_mm, rotations, q_refs, seeds, cold=cold)

    def solve_sequence_raw(
        self, positions_mm: FloatArray, rotations: FloatArray, q_start: FloatArray
    ) -> tuple[list[RawSolution], float] | None:
        """The back-end's own solutions of one limb's targets (m, ...) in order, unchecked.

        Each target is warm-started from the previous solution, the first
        from ``q_start``. Returns the solutions and the time [s], or None
        when the back-end has no sequence solver of its own (then the
        targets are solved one by one with :meth:`solve_raw`).
        """
        return self._solve_sequence(positions_mm, rotations, q_start)

    def solve_many(
        self, positions_mm: ArrayLike, rotations: ArrayLike, q_refs: ArrayLike,
        *, seeds: Sequence[int] | None = None, cold: bool = True,
    ) -> list[IKResult]:
        """Solve the IK of ``k`` limbs of this chain at once, each in its own base frame.

        Parameters
        ----------
        positions_mm
            Target grasp points, shape (k, 3) [mm].
        rotations
            Target tool rotations, shape (k, 3, 3).
        q_refs
            Reference configurations, shape (k, n) [rad] or [mm]; clipped into the limits.
        seeds
            One seed per limb for the stochastic solvers and the restart
            search (default 0, 1, ...).
        cold
            The references are no warm starts (default): a solver with a
            restart search (``ipopt``) searches for the pose from seeded random
            in-limit starts too. Trajectory tracking passes False after the
            first point, where the previous point's solution is the start.
        """
        p = as_array(positions_mm, (-1, 3), "target positions")
        k = p.shape[0]
        if k == 0:
            raise InvalidInputError("target positions: at least one target is needed")
        r = as_rotations(rotations, k, "target rotation")
        if seeds is None:
            seeds = list(range(k))
        elif len(seeds) != k:
            raise InvalidInputError(f"seeds: one seed per target is needed, got {len(seeds)} "
                                    f"for {k} targets")
        seeds = [positive_int("seed", s, minimum=0) for s in seeds]
        refs = self.clip(as_array(q_refs, (k, self.limb.n_joints), "q_ref"))
        return self._checked(p, r, refs, seeds, cold)

    def _checked(self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
                 seeds: list[int], cold: bool) -> list[IKResult]:
        """:meth:`.solve_many` on valid input: the back-end's solutions, clipped and measured."""
        raws, elapsed = self._solve_many(positions_mm, rotations, q_refs, seeds, cold=cold)
        return self._measured(raws, elapsed, positions_mm, rotations)

    def _measured(self, raws: Sequence[RawSolution], elapsed: float, positions_mm: FloatArray,
                  rotations: FloatArray) -> list[IKResult]:
        """The back-end's solutions to these targets, clipped and measured (``elapsed`` shared)."""
        qs = [self.clip(raw.q) for raw in raws]
        errors = self.pose_errors(np.array(qs), positions_mm, rotations)
        return [self.result(q, raw, errs, elapsed / len(raws))
                for q, raw, errs in zip(qs, raws, errors, strict=True)]

    def clip(self, q: FloatArray) -> FloatArray:
        """``q`` clipped into the joint limits."""
        return np.clip(q, self.limb.lower_limits, self.limb.upper_limits)

    def result(self, q: FloatArray, raw: RawSolution, errors: tuple[float, float],
               time_s: float) -> IKResult:
        """The checked result of a back-end's solution ``q`` (clipped) with its pose errors.

        Success means the pose is reached: both errors within the tolerances.
        """
        pos_err, rot_err = errors
        orientation_ok = rot_err <= self.orientation_tol_rad
        status = raw.status
        if not (orientation_ok or self.pins_orientation):
            status += (f"; orientation not enforced by the {self.name} objective "
                       f"(error {rot_err:.3g} rad)")
        ok = pos_err <= self.position_tol_mm and orientation_ok
        return IKResult(q, pos_err, rot_err, ok, raw.iterations, status, raw.method, time_s)

    def pose_errors(self, q: FloatArray, positions_mm: FloatArray,
                    rotations: FloatArray) -> list[tuple[float, float]]:
        """Position error [mm] and geodesic orientation error [rad] of solutions (m, n).

        Measured on the true FK, all in one mapped call of the pose problem's
        :attr:`~dualarm_opt.kinematics.pose_problem.PoseProblem.error_function`;
        each norm and angle is taken alone, so the numbers do not depend on how
        many are checked.
        """
        m = q.shape[0]
        if m == 0:
            return []
        if m not in self._error_batches:
            self._error_batches[m] = BatchEvaluator(self.problem.error_function, m)
        columns = np.concatenate([q, pack_targets(positions_mm, rotations)], axis=1)
        errors = self._error_batches[m](columns).reshape(m, 2)
        return list(zip(errors[:, 0].tolist(), errors[:, 1].tolist(), strict=True))

    def solve(
        self, position_mm: ArrayLike, rotation: ArrayLike, q_ref: ArrayLike, *, seed: int = 0
    ) -> IKResult:
        """Solve the IK of one limb for a tip target in its base frame.

        Parameters
        ----------
        position_mm
            Target tip position (3,) [mm], limb base frame.
        rotation
            Target tool rotation (3, 3).
        q_ref
            Reference configuration (n,) [rad] or [mm], for example the previous point's
            solution; clipped into the joint limits.
        seed
            Seed of the stochastic solvers (ignored by the deterministic ones),
            a non-negative integer.
        """
        p = as_array(position_mm, (3,), "target position")
        r = as_array(rotation, (3, 3), "target rotation")
        q = self.clip(as_array(q_ref, (self.limb.n_joints,), "q_ref"))
        return self._solve_one(p, r, q, positive_int("seed", seed, minimum=0))

    def _solve_one(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                   seed: int) -> IKResult:
        """:meth:`solve` on input of the right shapes (``q_ref`` clipped, the rotation unchecked).

        The common path: the rotation checked, then :meth:`.solve_many`'s. A
        back-end may answer more directly, as long as it checks the rotation
        (raising as :func:`~dualarm_opt.arrays.checked_rotations` does) and
        gives the common path's result.
        """
        return self._checked(position_mm[None], checked_rotations(rotation[None],
                                                                  "target rotation"),
                             q_ref[None], [seed], cold=True)[0]
