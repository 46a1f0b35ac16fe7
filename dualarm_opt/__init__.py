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
    UnknownNameError,
)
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

__version__ = "0.1.0"

__all__ = [
    "ClosedChain",
    "DualArmOptError",
    "DualArmRobot",
    "IKFailedError",
    "InputFileError",
    "InputScheme",
    "InvalidInputError",
    "InvalidParameterError",
    "RobotParameters",
    "SchemeEnumeration",
    "SchemePathCheck",
    "UnknownNameError",
    "__version__",
    "check_schemes_along",
    "enumerate_chain_schemes",
    "enumerate_schemes",
    "load_configuration",
    "reciprocal_product",
    "reciprocal_screws",
]
