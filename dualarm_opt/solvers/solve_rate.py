"""Solve rate from a cold start: random reachable targets of one limb, as TRAC-IK measures it.

``n`` configurations are drawn uniformly within the limb's limits (one turn
for a continuous joint) with
``numpy.random.default_rng(seed)``; their FK gives the targets (in the limb's
base frame), so every target is reachable within the limits. Each is solved
from the limb's home configuration with ``IKSolver.solve``, and success is
the solver's: the true pose errors within its tolerances.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_int
from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.rotations import rotvecs_from_matrices
from dualarm_opt.solvers.base import IKSolver
from dualarm_opt.solvers.restarts import sampling_bounds

#: Most random targets of one measurement: a million (about 20 minutes of
#: cold-start ipopt and 0.2 GB of results); more is refused before any is drawn.
MAX_TARGETS = 1_000_000


@dataclass(frozen=True)
class SolveRate:
    """Per-target results of a solve-rate run, and their summary.

    Attributes
    ----------
    limb
        The limb's name.
    solver
        The solver's registry name.
    targets_mm, target_rotvecs
        Target positions (n, 3) [mm] in the limb's base frame and rotation
        vectors (n, 3) [rad].
    q
        The solutions (n, joints) [rad] or [mm].
    success : numpy.ndarray of bool
        Per target, whether the pose was reached (n,).
    position_error_mm, orientation_error_rad, time_ms
        Per target (n,).
    """

    limb: str
    solver: str
    targets_mm: FloatArray
    target_rotvecs: FloatArray
    q: FloatArray
    success: np.ndarray[Any, np.dtype[np.bool_]]
    position_error_mm: FloatArray
    orientation_error_rad: FloatArray
    time_ms: FloatArray

    @property
    def n(self) -> int:
        """Number of targets."""
        return int(self.success.size)

    @property
    def solved(self) -> int:
        """Number of targets whose pose was reached."""
        return int(self.success.sum())

    def summary(self) -> dict[str, Any]:
        """Solve rate and percentiles (p50, p99, max): times of all targets, errors of successes."""
        return {
            "limb": self.limb, "solver": self.solver, "n": self.n, "solved": self.solved,
            "solve_rate": self.solved / self.n,
            "time_ms": _percentiles(self.time_ms),
            "position_error_mm": _percentiles(self.position_error_mm[self.success]),
            "orientation_error_rad": _percentiles(self.orientation_error_rad[self.success]),
        }

    def rows(self) -> list[dict[str, Any]]:
        """One row per target: the target, the solution, success, errors and time."""
        out = []
        for k in range(self.n):
            row: dict[str, Any] = dict(zip(("x_mm", "y_mm", "z_mm"), self.targets_mm[k].tolist(),
                                           strict=True))
            row.update(zip(("rx", "ry", "rz"), self.target_rotvecs[k].tolist(), strict=True))
            row.update({f"q{j + 1}": float(v) for j, v in enumerate(self.q[k])})
            row.update(success=bool(self.success[k]),
                       position_error_mm=float(self.position_error_mm[k]),
                       orientation_error_rad=float(self.orientation_error_rad[k]),
                       time_ms=float(self.time_ms[k]))
            out.append(row)
        return out


def _percentiles(values: FloatArray) -> dict[str, float | None]:
    if values.size == 0:
        return {"p50": None, "p99": None, "max": None}
    return {"p50": float(np.percentile(values, 50)), "p99": float(np.percentile(values, 99)),
            "max": float(values.max())}


def limb_index(mechanism: Mechanism, name: str | None) -> int:
    """The 0-based index of the limb called ``name`` (default the first limb)."""
    names = [limb.name for limb in mechanism.limbs]
    if name is None:
        return 0
    if name not in names:
        raise UnknownNameError("limb", name, names)
    return names.index(name)


def measure_solve_rate(
    mechanism: Mechanism,
    make: Callable[[LimbModel], IKSolver],
    *,
    limb: str | None = None,
    n: int = 10_000,
    seed: int = 0,
    progress: Callable[[int], None] | None = None,
) -> SolveRate:
    """Solve ``n`` random reachable targets of one limb from its home configuration.

    Parameters
    ----------
    mechanism
        The mechanism.
    make
        Builds the solver for the limb's model (for example
        ``lambda model: make_solver("exact", model, budget_ms=50)``).
    limb
        The limb's name (default the first limb).
    n
        Number of targets.
    seed
        Seed of the targets (``numpy.random.default_rng(seed)``); target k is
        solved with seed k.
    progress
        Called with the index of each solved target.
    """
    n = positive_int("n", n, maximum=MAX_TARGETS)
    seed = positive_int("seed", seed, minimum=0)
    model = LimbModel(mechanism, limb_index(mechanism, limb))
    solver = make(model)
    rng = np.random.default_rng(seed)
    configurations = rng.uniform(*sampling_bounds(model.lower_limits,
                                                  model.upper_limits),
                                 (n, model.n_joints))
    targets = np.zeros((n, 3))
    rotations = np.zeros((n, 3, 3))
    results = []
    for k, q in enumerate(configurations):
        targets[k], rotations[k] = model.arm_fk(q)
        results.append(solver.solve(targets[k], rotations[k], model.home_configuration, seed=k))
        if progress is not None:
            progress(k)
    return SolveRate(
        model.name, solver.name, targets, rotvecs_from_matrices(rotations),
        np.array([r.q for r in results]), np.array([r.success for r in results]),
        np.array([r.position_error_mm for r in results]),
        np.array([r.orientation_error_rad for r in results]),
        1e3 * np.array([r.solve_time_s for r in results]),
    )
