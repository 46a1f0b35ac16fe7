"""Design by optimisation: a mechanism's parameters and joint paths in one CasADi NLP."""

from dualarm_opt.design.design import (
    DesignInfeasibleError,
    DesignResult,
    StartOutcome,
    design,
    design_setup,
)
from dualarm_opt.design.objectives import DESIGN_OBJECTIVES
from dualarm_opt.design.parametric import DesignParameterError, ParametricMechanism
from dualarm_opt.design.problem import Check, DesignProblem, DesignSetup, Solution

__all__ = [
    "DESIGN_OBJECTIVES",
    "Check",
    "DesignInfeasibleError",
    "DesignParameterError",
    "DesignProblem",
    "DesignResult",
    "DesignSetup",
    "ParametricMechanism",
    "Solution",
    "StartOutcome",
    "design",
    "design_setup",
]
