"""Particle swarm IK of the paper (section 2.2.3, eq. 12) with pyswarms.

The objective of eq. (12), per arm and point, is::

    |p - p_t| + alpha |(R22, R32, R33) - (r22, r32, r33)| + alpha |q - q_ref|

with alpha = 1e3 and the joint limits as bounds. It is built once as a
CasADi function and mapped over the swarm, so one call evaluates every
particle; when a C compiler is present the mapped function runs as compiled
C, with the same bits (:mod:`dualarm_opt.compiled`). ``objective="full-pose"``
replaces the three entries of R by all nine.

pyswarms draws from numpy's global random state; the solver seeds it for the
solve and restores the caller's state afterwards. One pyswarms optimiser is
built per solver and reset for every solve: building one parses pyswarms'
logging configuration six times (about 1.5 ms), while a reset draws the same
random numbers as a construction, so the swarm's path is the same.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.kinematics import (
    TARGET_SIZE,
    BatchEvaluator,
    LimbKinematics,
    pack_targets,
    unpack_target,
)
from dualarm_opt.solvers.base import IKSolver, RawSolution

#: Entries of R in the paper's objective: R22, R32, R33 (1-based) as row-major indices.
PAPER_ROTATION_ENTRIES = (4, 7, 8)
OBJECTIVES = {"paper": PAPER_ROTATION_ENTRIES, "full-pose": tuple(range(9))}
#: Largest swarm and iteration count accepted: a swarm of 100,000 particles takes
#: about 0.1 GB per limb solver and 100,000 iterations about an hour per point.
MAX_PARTICLES = 100_000
MAX_ITERATIONS = 100_000


_LOGGING_CONFIG = Path(__file__).with_name("pyswarms_logging.yaml")


@contextmanager
def _pyswarms_logging_untouched() -> Iterator[None]:
    """Keep pyswarms from reconfiguring logging.

    pyswarms' reporters call ``logging.config.dictConfig`` when pyswarms is
    imported and whenever an optimiser is built: the root logger is reset and a
    ``report.log`` file is opened in the working folder. Pointing ``LOG_CFG``
    at an incremental (empty) configuration makes that a no-op.
    """
    saved = os.environ.get("LOG_CFG")
    os.environ["LOG_CFG"] = str(_LOGGING_CONFIG)
    try:
        yield
    finally:
        if saved is None:
            del os.environ["LOG_CFG"]
        else:
            os.environ["LOG_CFG"] = saved


@cache
def _global_best_pso() -> Any:
    """The pyswarms optimiser class, imported on first use (with scipy.spatial, 0.5 s)."""
    with _pyswarms_logging_untouched():
        from pyswarms.single import GlobalBestPSO
    # pyswarms logs every optimiser start at INFO; keep it to warnings.
    logging.getLogger("pyswarms").setLevel(logging.WARNING)
    return GlobalBestPSO


@contextmanager
def isolated_global_seed(seed: int) -> Iterator[None]:
    """Seed numpy's global random state for a block, then restore the caller's state."""
    saved = np.random.get_state()  # noqa: NPY002 - pyswarms uses the global state
    np.random.seed(seed % 2**32)  # noqa: NPY002
    try:
        yield
    finally:
        np.random.set_state(saved)  # noqa: NPY002


class PsoSolver(IKSolver):
    """Global-best PSO on the paper's objective, the whole swarm per CasADi call.

    Parameters
    ----------
    limb
        The limb's kinematics.
    objective
        ``"paper"`` (eq. 12: R22, R32, R33) or ``"full-pose"`` (all of R).
    alpha
        Penalty factor of the orientation and continuity terms.
    n_particles
        Swarm size (paper: 500).
    iterations
        Iteration cap.
    ftol, ftol_iter
        Stop when the best cost changes by less than ``ftol`` (relative) for
        ``ftol_iter`` consecutive iterations.
    w, c1, c2
        Inertia and acceleration coefficients (paper: 0.7298, 1.49618).
    velocity_clamp
        Largest particle step per iteration and joint [rad, or mm for a
        prismatic joint].
    init_spread
        Standard deviation of the initial swarm around ``q_ref`` [rad, or mm
        for a prismatic joint]; None
        spreads it uniformly over the joint limits. ``q_ref`` itself is always
        one particle.
    compile
        Evaluate the objective as compiled C when a C compiler is present
        (same results, about 4.5 times faster); False keeps CasADi's
        interpreter. ``options()["compiled"]`` tells which one runs.
    **tolerances
        ``position_tol_mm`` (default 1 mm) and ``orientation_tol_rad``
        (default 0.01 rad) of :class:`.IKSolver`. They decide whether the pose
        is reached. Eq. (12) weighs orientation no more than continuity, so
        under ``"paper"`` the orientation drifts: such points are reported as
        not reached, and a trajectory solve fails only on the position.
    """

    name = "pso"
    stochastic = True
    default_position_tol_mm = 1.0
    default_orientation_tol_rad = 0.01

    def __init__(
        self,
        limb: LimbKinematics,
        *,
        objective: str = "paper",
        alpha: float = 1e3,
        n_particles: int = 500,
        iterations: int = 100,
        ftol: float = 1e-12,
        ftol_iter: int = 50,
        w: float = 0.7298,
        c1: float = 1.49618,
        c2: float = 1.49618,
        velocity_clamp: float = 0.5,
        init_spread: float | None = 0.05,
        compile: bool = True,
        **tolerances: float,
    ) -> None:
        if objective not in OBJECTIVES:
            raise UnknownNameError("PSO objective", objective, OBJECTIVES)
        super().__init__(limb, **tolerances)
        self.objective = objective
        self.alpha = positive_float("alpha", alpha)
        self.n_particles = positive_int("n_particles", n_particles, minimum=2,
                                        maximum=MAX_PARTICLES)
        self.iterations = positive_int("iterations", iterations, maximum=MAX_ITERATIONS)
        self.ftol = positive_float("ftol", ftol, allow_zero=True)
        self.ftol_iter = positive_int("ftol_iter", ftol_iter)
        self.coefficients = {"w": positive_float("w", w, allow_zero=True),
                             "c1": positive_float("c1", c1, allow_zero=True),
                             "c2": positive_float("c2", c2, allow_zero=True)}
        self.velocity_clamp = positive_float("velocity_clamp", velocity_clamp)
        self.init_spread = (None if init_spread is None else
                                positive_float("init_spread", init_spread,
                                               allow_zero=True))
        self._cost = BatchEvaluator(self._build_cost(OBJECTIVES[objective]), n_particles,
                                    compile=compile)
        self._optimizer: Any = None

    def _build_cost(self, entries: tuple[int, ...]) -> ca.Function:
        """The objective of the module docstring on the pose problem's packed target."""
        n = self.problem.n_joints
        q, q_ref = ca.SX.sym("q", n), ca.SX.sym("q_ref", n)
        target = ca.SX.sym("target", TARGET_SIZE)
        p_t, r_t = unpack_target(target)
        p, r = self.problem.tip(q)
        selected = ca.vertcat(*[r[k // 3, k % 3] for k in entries])  # row-major entries
        selected_t = ca.vertcat(*[r_t[k // 3, k % 3] for k in entries])
        cost = (
            ca.norm_2(p - p_t)
            + self.alpha * ca.norm_2(selected - selected_t)
            + self.alpha * ca.norm_2(q - q_ref)
        )
        return ca.Function("pso_cost", [q, target, q_ref], [cost])

    @property
    def pins_orientation(self) -> bool:
        """False for ``"paper"``: three entries of R do not pin an orientation."""
        return self.objective != "paper"

    def options(self) -> dict[str, Any]:
        """Settings for reports."""
        return {
            **super().options(), "objective": self.objective, "alpha": self.alpha,
            "n_particles": self.n_particles, "iterations": self.iterations,
            "ftol": self.ftol, "ftol_iter": self.ftol_iter, **self.coefficients,
            "velocity_clamp": self.velocity_clamp, "init_spread": self.init_spread,
            "compiled": self._cost.compiled,
        }

    def _swarm_optimizer(self, init: FloatArray) -> Any:
        """The solver's pyswarms optimiser, built on first use, with ``init`` as its swarm.

        Building draws numbers from the global random state; it happens under
        a fixed seed so that the caller's state is left alone.
        """
        if self._optimizer is None:
            with isolated_global_seed(0), _pyswarms_logging_untouched():
                self._optimizer = _global_best_pso()(
                    n_particles=self.n_particles,
                    dimensions=self.limb.n_joints,
                    options=dict(self.coefficients),
                    bounds=(self.limb.lower_limits, self.limb.upper_limits),
                    bh_strategy="nearest",
                    velocity_clamp=(-self.velocity_clamp, self.velocity_clamp),
                    ftol=self.ftol,
                    ftol_iter=self.ftol_iter,
                    init_pos=init,
                )
        self._optimizer.init_pos = init
        return self._optimizer

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        target = pack_targets(position_mm[None], rotation[None])[0]
        lower, upper = self.limb.lower_limits, self.limb.upper_limits

        def swarm_cost(x: FloatArray) -> FloatArray:
            return self._cost(x, target, q_ref)

        rng = np.random.default_rng(seed)
        if self.init_spread is None:
            init = rng.uniform(lower, upper, size=(self.n_particles, self.limb.n_joints))
        else:
            init = q_ref + rng.normal(0.0, self.init_spread,
                                      (self.n_particles, self.limb.n_joints))
            init = np.clip(init, lower, upper)
        init[0] = q_ref  # the previous point's solution is one of the particles
        optimizer = self._swarm_optimizer(init)
        # pyswarms draws from the global state when it builds the swarm and at
        # every step: both happen inside the isolated block. A new optimiser
        # builds its swarm twice (SwarmOptimizer.__init__ and
        # GlobalBestPSO.__init__ both reset it), drawing the initial velocities
        # twice; two resets draw the same numbers.
        with isolated_global_seed(seed):
            optimizer.reset()
            optimizer.reset()
            best_cost, best_pos = optimizer.optimize(
                swarm_cost, iters=self.iterations, verbose=False
            )
        iterations = len(optimizer.cost_history)
        stopped = iterations < self.iterations
        status = (
            f"{'converged (ftol)' if stopped else 'iteration cap'} after {iterations} "
            f"iterations, best cost {best_cost:.6g}"
        )
        return RawSolution(np.asarray(best_pos, dtype=float), iterations, status, self.name)
