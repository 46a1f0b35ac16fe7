"""dualarm_opt: which joints of a closed-chain mechanism to actuate.

A mechanism is a platform held by serial limbs (two 7-joint arms holding one
object, a dual Panda, a Stewart platform, or a mechanism file with URDF
limbs). The library builds its kinematics once in CasADi symbols, enumerates
the valid actuation schemes by screw theory, solves the inverse kinematics
along trajectories (PSO, IPOPT, QP), and picks the scheme whose actuated
joints move most smoothly, as the paper does for its dual-arm robot.
"""

import importlib
from typing import Any

from dualarm_opt.interrupts import held_during_import

# A Ctrl-C during these imports is recorded rather than lost in CasADi's bindings.
with held_during_import():
    from dualarm_opt.exceptions import (
        DualArmOptError,
        IKFailedError,
        InputFileError,
        InvalidInputError,
        InvalidParameterError,
        OutputPathError,
        PluginError,
        UnknownNameError,
    )
    from dualarm_opt.home import HomeNotFoundError, HomeResult, LimbHome, find_home, with_home
    from dualarm_opt.mechanism import (
        BUILTIN_MECHANISMS,
        Joint,
        Limb,
        LinkInertia,
        Mechanism,
        Mimic,
        StudyDefaults,
        get_mechanism,
        get_study_defaults,
        load_mechanism,
        load_study_defaults,
    )
    from dualarm_opt.physics.dynamics import ChainDynamics, Motors, SchemeDynamics
    from dualarm_opt.physics.motion import (
        MotionProfile,
        acceleration_variance,
        joint_motion,
        scheme_index,
    )
    from dualarm_opt.physics.statics import Payload, SchemeStatics, scheme_statics
    from dualarm_opt.schemes import (
        ClosedChain,
        InputScheme,
        SchemeEnumeration,
        SchemePathCheck,
        check_schemes_along,
        enumerate_chain_schemes,
        enumerate_schemes,
        mobility,
        reciprocal_product,
        reciprocal_screws,
        scheme_for,
    )
    from dualarm_opt.selection import (
        SchemeScore,
        SeedStudy,
        SelectionOptions,
        SelectionResult,
        SolverSelection,
        rank_schemes,
        select_scheme,
        select_schemes,
    )
    from dualarm_opt.solvers import (
        SOLVERS,
        IKResult,
        IKSolver,
        LimbSolvers,
        TrajectoryIKResult,
        make_limb_solvers,
        make_solver,
        solve_trajectory,
    )
    from dualarm_opt.timing import retimed
    from dualarm_opt.trajectory import (
        Trajectory,
        arc,
        from_poses,
        get_trajectory,
        line,
        load_trajectory,
    )

__version__ = "0.1.0"

#: Names imported on first use: the paper study draws figures, and matplotlib
#: alone would double the time of ``import dualarm_opt``; the paper's robot is a
#: plugin (its entry points load it when a registry is first read).
_LAZY = {"PaperStudy": "dualarm_opt.paper.study", "run_paper_study": "dualarm_opt.paper.study",
         "RobotParameters": "dualarm_opt.paper", "paper_mechanism": "dualarm_opt.paper",
         "paper_trajectory": "dualarm_opt.paper"}


def __getattr__(name: str) -> Any:
    """Import the paper study's names when they are first used (PEP 562)."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'dualarm_opt' has no attribute {name!r}")

__all__ = [
    "BUILTIN_MECHANISMS",
    "SOLVERS",
    "ChainDynamics",
    "ClosedChain",
    "DualArmOptError",
    "HomeNotFoundError",
    "HomeResult",
    "IKFailedError",
    "IKResult",
    "IKSolver",
    "InputFileError",
    "InputScheme",
    "InvalidInputError",
    "InvalidParameterError",
    "Joint",
    "Limb",
    "LimbHome",
    "LimbSolvers",
    "LinkInertia",
    "Mechanism",
    "Mimic",
    "MotionProfile",
    "Motors",
    "OutputPathError",
    "PaperStudy",
    "Payload",
    "PluginError",
    "RobotParameters",
    "SchemeDynamics",
    "SchemeEnumeration",
    "SchemePathCheck",
    "SchemeScore",
    "SchemeStatics",
    "SeedStudy",
    "SelectionOptions",
    "SelectionResult",
    "SolverSelection",
    "StudyDefaults",
    "Trajectory",
    "TrajectoryIKResult",
    "UnknownNameError",
    "__version__",
    "acceleration_variance",
    "arc",
    "check_schemes_along",
    "enumerate_chain_schemes",
    "enumerate_schemes",
    "find_home",
    "from_poses",
    "get_mechanism",
    "get_study_defaults",
    "get_trajectory",
    "joint_motion",
    "line",
    "load_mechanism",
    "load_study_defaults",
    "load_trajectory",
    "make_limb_solvers",
    "make_solver",
    "mobility",
    "paper_mechanism",
    "paper_trajectory",
    "rank_schemes",
    "reciprocal_product",
    "reciprocal_screws",
    "retimed",
    "run_paper_study",
    "scheme_for",
    "scheme_index",
    "scheme_statics",
    "select_scheme",
    "select_schemes",
    "solve_trajectory",
    "with_home",
]
