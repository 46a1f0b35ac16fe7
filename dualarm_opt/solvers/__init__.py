"""IK solvers behind one interface, registered by name.

- :mod:`~dualarm_opt.solvers.base`: the single-limb interface (:class:`.IKSolver`, its result);
- :mod:`~dualarm_opt.solvers.pso`, :mod:`~dualarm_opt.solvers.ipopt`,
  :mod:`~dualarm_opt.solvers.qp`: the solvers for any chain;
- :mod:`~dualarm_opt.solvers.restarts`: the cold-start search of the exact solvers;
- :mod:`~dualarm_opt.solvers.trajectory_ik`: every limb of a mechanism along a trajectory;
- :mod:`~dualarm_opt.solvers.registry`: solvers by name and per mechanism;
- :mod:`~dualarm_opt.solvers.solve_rate`: measured cold-start solve rates.
"""

from dualarm_opt.kinematics import LimbKinematics
from dualarm_opt.solvers.base import IKResult, IKSolver, RawSolution
from dualarm_opt.solvers.ipopt import IpoptSolver
from dualarm_opt.solvers.pso import PsoSolver
from dualarm_opt.solvers.qp import QpSolver
from dualarm_opt.solvers.registry import (
    SOLVERS,
    SolverCache,
    SolverPlugin,
    check_solver_for,
    check_solver_options,
    generic_solvers,
    is_stochastic,
    make_limb_solvers,
    make_solver,
    reference_solver,
    register_solver,
    solver_option_names,
    solvers_for,
)
from dualarm_opt.solvers.trajectory_ik import (
    LimbPaths,
    LimbSolvers,
    TrajectoryIKResult,
    solve_trajectory,
)

__all__ = [
    "SOLVERS",
    "IKResult",
    "IKSolver",
    "IpoptSolver",
    "LimbKinematics",
    "LimbPaths",
    "LimbSolvers",
    "PsoSolver",
    "QpSolver",
    "RawSolution",
    "SolverCache",
    "SolverPlugin",
    "TrajectoryIKResult",
    "check_solver_for",
    "check_solver_options",
    "generic_solvers",
    "is_stochastic",
    "make_limb_solvers",
    "make_solver",
    "reference_solver",
    "register_solver",
    "solve_trajectory",
    "solver_option_names",
    "solvers_for",
]
