"""IK solvers behind one interface, registered by name (``pso``, ``ipopt``, ``qp``).

>>> from dualarm_opt import DualArmRobot
>>> sorted(SOLVERS)
['ipopt', 'pso', 'qp']
>>> make_solver("newton", DualArmRobot())
Traceback (most recent call last):
...
dualarm_opt.exceptions.UnknownNameError: unknown solver 'newton'; available: ipopt, pso, qp
"""

from __future__ import annotations

from typing import Any

from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.model import DualArmRobot
from dualarm_opt.solvers.base import (
    IKResult,
    IKSolver,
    RawSolution,
    TrajectoryIKResult,
    geodesic_angle,
    solve_trajectory,
)
from dualarm_opt.solvers.ipopt import IpoptSolver
from dualarm_opt.solvers.pso import PsoSolver
from dualarm_opt.solvers.qp import QpSolver

#: Registered solver classes by name.
SOLVERS: dict[str, type[IKSolver]] = {cls.name: cls for cls in (PsoSolver, IpoptSolver, QpSolver)}


def make_solver(name: str, robot: DualArmRobot, **options: Any) -> IKSolver:
    """Build the solver registered as ``name`` for ``robot``.

    Raises :class:`~dualarm_opt.exceptions.UnknownNameError`, listing the
    registered names, for an unknown ``name``.
    """
    if name not in SOLVERS:
        raise UnknownNameError("solver", name, SOLVERS)
    return SOLVERS[name](robot, **options)


__all__ = [
    "SOLVERS",
    "IKResult",
    "IKSolver",
    "IpoptSolver",
    "PsoSolver",
    "QpSolver",
    "RawSolution",
    "TrajectoryIKResult",
    "geodesic_angle",
    "make_solver",
    "solve_trajectory",
]
