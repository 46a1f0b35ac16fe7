"""dualarm_opt: actuator input scheme selection for a dual-arm robot.

Two 7-joint arms holding one object form a closed chain with mobility 8. The
library enumerates the valid 8-actuator schemes by screw theory, solves the
inverse kinematics along trajectories (PSO, IPOPT, QP) on one symbolic CasADi
model, and picks the scheme whose actuated joints move most smoothly.
"""

from dualarm_opt.exceptions import (
    DualArmOptError,
    IKFailedError,
    InputFileError,
    InvalidInputError,
    InvalidParameterError,
    OutputPathError,
    UnknownNameError,
)
from dualarm_opt.metrics import MotionProfile, acceleration_variance, joint_motion, scheme_index
from dualarm_opt.model import DualArmRobot, RobotParameters, load_configuration
from dualarm_opt.screws import (
    ClosedChain,
    InputScheme,
    SchemeEnumeration,
    SchemePathCheck,
    check_schemes_along,
    enumerate_chain_schemes,
    enumerate_schemes,
    reciprocal_product,
    reciprocal_screws,
)
from dualarm_opt.selection import (
    SchemeScore,
    SeedStudy,
    SelectionResult,
    SolverSelection,
    rank_schemes,
    select_scheme,
)
from dualarm_opt.solvers import (
    SOLVERS,
    IKResult,
    IKSolver,
    TrajectoryIKResult,
    make_solver,
    solve_trajectory,
)
from dualarm_opt.study import PaperStudy, run_paper_study
from dualarm_opt.trajectory import (
    Trajectory,
    arc,
    from_poses,
    get_trajectory,
    line,
    load_trajectory,
    paper_trajectory,
)

__version__ = "0.1.0"

__all__ = [
    "SOLVERS",
    "ClosedChain",
    "DualArmOptError",
    "DualArmRobot",
    "IKFailedError",
    "IKResult",
    "IKSolver",
    "InputFileError",
    "InputScheme",
    "InvalidInputError",
    "InvalidParameterError",
    "MotionProfile",
    "OutputPathError",
    "PaperStudy",
    "RobotParameters",
    "SchemeEnumeration",
    "SchemePathCheck",
    "SchemeScore",
    "SeedStudy",
    "SelectionResult",
    "SolverSelection",
    "Trajectory",
    "TrajectoryIKResult",
    "UnknownNameError",
    "__version__",
    "acceleration_variance",
    "arc",
    "check_schemes_along",
    "enumerate_chain_schemes",
    "enumerate_schemes",
    "from_poses",
    "get_trajectory",
    "joint_motion",
    "line",
    "load_configuration",
    "load_trajectory",
    "make_solver",
    "paper_trajectory",
    "rank_schemes",
    "reciprocal_product",
    "reciprocal_screws",
    "run_paper_study",
    "scheme_index",
    "select_scheme",
    "solve_trajectory",
]
