"""Design by optimisation: a mechanism's parameters and joint paths in one CasADi NLP."""

from dualarm_opt.design.design import (
    CandidateDesign,
    DesignResult,
    StartOutcome,
    design,
    design_candidates,
    design_setup,
)
from dualarm_opt.design.objectives import DESIGN_OBJECTIVES
from dualarm_opt.design.parametric import DesignParameterError, ParametricMechanism
from dualarm_opt.design.problem import DesignProblem
from dualarm_opt.design.setup import DesignSetup
from dualarm_opt.design.solution import Check, Solution
from dualarm_opt.exceptions import DesignInfeasibleError

__all__ = [
    "DESIGN_OBJECTIVES",
    "CandidateDesign",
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
    "design_candidates",
    "design_setup",
]
