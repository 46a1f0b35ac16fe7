"""Actuator input schemes of a closed chain, found by screw theory.

One concept a module: :mod:`~dualarm_opt.schemes.scheme` says what a scheme
is and how it is named, :mod:`~dualarm_opt.schemes.screws` holds the screw
algebra of the closed chain (twists, loop-closure matrix, mobility),
:mod:`~dualarm_opt.schemes.screening` the tuned rank test of passive sets,
:mod:`~dualarm_opt.schemes.enumeration` the enumeration of the valid schemes
at one configuration, :mod:`~dualarm_opt.schemes.secular` the smallest
singular values of many passive blocks without their SVDs, and
:mod:`~dualarm_opt.schemes.path_check` the check of schemes along a path.
Without enumeration: :mod:`~dualarm_opt.schemes.matroid` holds the linear
matroid whose bases are the valid actuated sets and its greedy algorithm,
:mod:`~dualarm_opt.schemes.intersection` the intersection with the limbs'
partition matroid (per-limb counts), :mod:`~dualarm_opt.schemes.best` the k
best schemes (Lawler-Murty ranking) and :mod:`~dualarm_opt.schemes.sampling`
counts estimated from random sets. On a tree with loop closures:
:mod:`~dualarm_opt.schemes.validity` holds the mobility with dependent
constraints, the output mobility, the idle motions and the matroids of the
two validity modes, :mod:`~dualarm_opt.schemes.tree_schemes` the k best
schemes, their count and the designers' verdict. Their public names are
importable from here.
"""

from dualarm_opt.schemes.best import (
    RankedSchemes,
    best_by_score,
    lawler_murty,
    rank_bases,
)
from dualarm_opt.schemes.enumeration import (
    MAX_ALL_SUBSETS,
    MAX_PASSIVE_SETS,
    SENSITIVE_GAP,
    DecisionGap,
    SchemeEnumeration,
    enumerate_chain_schemes,
    enumerate_schemes,
    enumeration_size,
    passive_set_count,
    per_limb_counts,
)
from dualarm_opt.schemes.intersection import max_weight_common_basis
from dualarm_opt.schemes.matroid import (
    Decisions,
    LinearMatroid,
    RowSpan,
    greedy_basis,
    null_space_matroid,
    row_matroid,
    scheme_matroid,
    tie_keys,
)
from dualarm_opt.schemes.path_check import SchemePathCheck, check_schemes_along
from dualarm_opt.schemes.sampling import (
    DEFAULT_SAMPLES,
    SchemeCountEstimate,
    estimate_basis_count,
    estimate_scheme_count,
    wilson_interval,
)
from dualarm_opt.schemes.scheme import (
    InputScheme,
    actuated_by_limb,
    actuator_names,
    as_schemes,
    joint_label,
    limb_and_joint,
    scheme_for,
    scheme_joint_sets,
    split_text,
)
from dualarm_opt.schemes.screening import (
    CHUNK,
    PILOT,
    SCREEN_PAYS_BELOW,
    chunked_conditioning,
    conditioning,
    on_threads,
)
from dualarm_opt.schemes.screws import (
    DEFAULT_RTOL,
    ClosedChain,
    mechanism_chain,
    mobility,
    passive_count,
    reciprocal_product,
    reciprocal_screws,
    reference_twists,
    scale_twists,
    shift_twists,
)
from dualarm_opt.schemes.tree_schemes import (
    DesignersVerdict,
    SchemeCount,
    TreeSchemes,
    rank_tree_schemes,
)
from dualarm_opt.schemes.validity import MODES, MobilityAnalysis, Mode, analyse_mobility

__all__ = [
    "CHUNK",
    "DEFAULT_RTOL",
    "DEFAULT_SAMPLES",
    "MAX_ALL_SUBSETS",
    "MAX_PASSIVE_SETS",
    "MODES",
    "PILOT",
    "SCREEN_PAYS_BELOW",
    "SENSITIVE_GAP",
    "ClosedChain",
    "DecisionGap",
    "Decisions",
    "DesignersVerdict",
    "InputScheme",
    "LinearMatroid",
    "MobilityAnalysis",
    "Mode",
    "RankedSchemes",
    "RowSpan",
    "SchemeCount",
    "SchemeCountEstimate",
    "SchemeEnumeration",
    "SchemePathCheck",
    "TreeSchemes",
    "actuated_by_limb",
    "actuator_names",
    "analyse_mobility",
    "as_schemes",
    "best_by_score",
    "check_schemes_along",
    "chunked_conditioning",
    "conditioning",
    "enumerate_chain_schemes",
    "enumerate_schemes",
    "enumeration_size",
    "estimate_basis_count",
    "estimate_scheme_count",
    "greedy_basis",
    "joint_label",
    "lawler_murty",
    "limb_and_joint",
    "max_weight_common_basis",
    "mechanism_chain",
    "mobility",
    "null_space_matroid",
    "on_threads",
    "passive_count",
    "passive_set_count",
    "per_limb_counts",
    "rank_bases",
    "rank_tree_schemes",
    "reciprocal_product",
    "reciprocal_screws",
    "reference_twists",
    "row_matroid",
    "scale_twists",
    "scheme_for",
    "scheme_joint_sets",
    "scheme_matroid",
    "shift_twists",
    "split_text",
    "tie_keys",
    "wilson_interval",
]
