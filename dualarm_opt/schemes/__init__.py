"""Actuator input schemes of a closed chain, found by screw theory.

One concept a module: :mod:`~dualarm_opt.schemes.scheme` says what a scheme
is and how it is named, :mod:`~dualarm_opt.schemes.screws` holds the screw
algebra of the closed chain (twists, loop-closure matrix, mobility),
:mod:`~dualarm_opt.schemes.screening` the tuned rank test of passive sets,
:mod:`~dualarm_opt.schemes.enumeration` the enumeration of the valid schemes
at one configuration, :mod:`~dualarm_opt.schemes.secular` the smallest
singular values of many passive blocks without their SVDs, and
:mod:`~dualarm_opt.schemes.path_check` the check of schemes along a path.
Their public names are importable from here.
"""

from dualarm_opt.schemes.enumeration import (
    MAX_ALL_SUBSETS,
    MAX_PASSIVE_SETS,
    SENSITIVE_GAP,
    DecisionGap,
    SchemeEnumeration,
    enumerate_chain_schemes,
    enumerate_schemes,
    passive_set_count,
    per_limb_counts,
)
from dualarm_opt.schemes.path_check import SchemePathCheck, check_schemes_along
from dualarm_opt.schemes.scheme import (
    InputScheme,
    actuated_by_limb,
    actuator_names,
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

__all__ = [
    "CHUNK",
    "DEFAULT_RTOL",
    "MAX_ALL_SUBSETS",
    "MAX_PASSIVE_SETS",
    "PILOT",
    "SCREEN_PAYS_BELOW",
    "SENSITIVE_GAP",
    "ClosedChain",
    "DecisionGap",
    "InputScheme",
    "SchemeEnumeration",
    "SchemePathCheck",
    "actuated_by_limb",
    "actuator_names",
    "check_schemes_along",
    "chunked_conditioning",
    "conditioning",
    "enumerate_chain_schemes",
    "enumerate_schemes",
    "joint_label",
    "limb_and_joint",
    "mechanism_chain",
    "mobility",
    "on_threads",
    "passive_count",
    "passive_set_count",
    "per_limb_counts",
    "reciprocal_product",
    "reciprocal_screws",
    "reference_twists",
    "scale_twists",
    "scheme_for",
    "scheme_joint_sets",
    "shift_twists",
    "split_text",
]
