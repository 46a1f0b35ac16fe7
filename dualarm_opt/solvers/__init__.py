"""IK solvers behind one interface, registered by name.

- :mod:`~dualarm_opt.solvers.base`: the single-limb interface (:class:`.IKSolver`, its result);
- :mod:`~dualarm_opt.solvers.pso`, :mod:`~dualarm_opt.solvers.ipopt`,
  :mod:`~dualarm_opt.solvers.exact`, :mod:`~dualarm_opt.solvers.qp`: the solvers for any chain;
- :mod:`~dualarm_opt.solvers.restarts` and :mod:`~dualarm_opt.solvers.newton`: the
  cold-start search and the warm-start iteration of ``exact`` and ``ipopt``;
- :mod:`~dualarm_opt.solvers.trajectory_ik`: every limb of a mechanism along a trajectory,
  and :mod:`~dualarm_opt.solvers.trajectory_result`, what it gives;
- :mod:`~dualarm_opt.solvers.registry`: solvers by name and per mechanism;
- :mod:`~dualarm_opt.solvers.solve_rate`: measured cold-start solve rates.
"""

from dualarm_opt.kinematics import LimbKinematics
from dualarm_opt.solvers.base import IKResult, IKSolver, RawSolution
from dualarm_opt.solvers.exact import ExactSolver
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
from dualarm_opt.solvers.trajectory_ik import LimbSolvers, solve_trajectory
from dualarm_opt.solvers.trajectory_result import LimbPaths, TrajectoryIKResult

__all__ = [
    "SOLVERS",
    "ExactSolver",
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
