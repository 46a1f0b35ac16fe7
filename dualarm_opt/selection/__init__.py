"""Selection of the best input scheme along a trajectory, under several solvers.

For each solver the joint trajectories are solved, the acceleration variance
of every joint computed (eq. 14-15) and each candidate's Q summed over its
actuated joints. Schemes whose Q differ by less than a relative tolerance are
*tied*: they share a rank and are reported together, never as a winner and a
loser. For stochastic solvers (``pso``) the study is repeated over seeds; a
best scheme that changes with the seed is solver noise, and the result says so.
Physical criteria can be ranked beside Q, with their Pareto set and one
recommended scheme.

- :mod:`~dualarm_opt.selection.ranking`: the one score type, rankings and ties;
- :mod:`~dualarm_opt.selection.criteria`: the registry of criteria;
- :mod:`~dualarm_opt.selection.pareto`: the Pareto set, the recommendation;
- :mod:`~dualarm_opt.selection.criteria_result`: every candidate under the criteria;
- :mod:`~dualarm_opt.selection.runs`: one solver run's ranking, Kendall's tau;
- :mod:`~dualarm_opt.selection.seeds`: a stochastic solver over seeds;
- :mod:`~dualarm_opt.selection.candidates`: the candidate schemes;
- :mod:`~dualarm_opt.selection.options`: every option in one checked object;
- :mod:`~dualarm_opt.selection.jobs`: the trajectory solves as jobs, over worker processes;
- :mod:`~dualarm_opt.selection.select`: the selection and its result.
"""

from dualarm_opt.selection.candidates import (
    check_candidates,
    check_reference_closes,
    default_candidates,
)
from dualarm_opt.selection.criteria import (
    CRITERIA,
    CRITERION_REGISTRY,
    CRITERION_UNITS,
    Q_CRITERION,
    CandidatePath,
    Criterion,
    check_criteria,
    check_payload_needed,
    check_weights,
    needs_statics,
    register_criterion,
)
from dualarm_opt.selection.criteria_result import CriteriaResult, evaluate_criteria
from dualarm_opt.selection.options import SelectionOptions, check_solver_names
from dualarm_opt.selection.pareto import Recommendation, pareto_set, recommend
from dualarm_opt.selection.ranking import (
    DEFAULT_TIE_RTOL,
    SchemeScore,
    check_tie_rtol,
    rank_schemes,
    rank_values,
    tie_groups,
)
from dualarm_opt.selection.runs import SolverSelection, kendall_tau
from dualarm_opt.selection.seeds import SeedStudy, seed_study
from dualarm_opt.selection.select import SelectionResult, select_scheme, select_schemes

__all__ = [
    "CRITERIA",
    "CRITERION_REGISTRY",
    "CRITERION_UNITS",
    "DEFAULT_TIE_RTOL",
    "Q_CRITERION",
    "CandidatePath",
    "CriteriaResult",
    "Criterion",
    "Recommendation",
    "SchemeScore",
    "SeedStudy",
    "SelectionOptions",
    "SelectionResult",
    "SolverSelection",
    "check_candidates",
    "check_criteria",
    "check_payload_needed",
    "check_reference_closes",
    "check_solver_names",
    "check_tie_rtol",
    "check_weights",
    "default_candidates",
    "evaluate_criteria",
    "kendall_tau",
    "needs_statics",
    "pareto_set",
    "rank_schemes",
    "rank_values",
    "recommend",
    "register_criterion",
    "seed_study",
    "select_scheme",
    "select_schemes",
    "tie_groups",
]
