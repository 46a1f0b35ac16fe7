"""The generic library's built-in mechanisms and the registry of built-ins.

Each built-in is an entry point of group ``dualarm_opt.mechanisms``
(:mod:`dualarm_opt.plugins`): the dual Panda and the Stewart platform here,
the paper's robot in :mod:`dualarm_opt.paper`. Importing a module registers
nothing.
"""

from dualarm_opt.mechanism.builtins.dual_panda import DUAL_PANDA_PLUGIN, dual_panda_mechanism
from dualarm_opt.mechanism.builtins.registry import (
    BUILTIN_MECHANISMS,
    BuiltinMechanism,
    PublishedCounts,
    get_mechanism,
    get_study_defaults,
    mechanism_names,
    mechanism_plugin,
    register_mechanism,
)
from dualarm_opt.mechanism.builtins.stewart import STEWART_PLUGIN, stewart_mechanism

__all__ = [
    "BUILTIN_MECHANISMS",
    "DUAL_PANDA_PLUGIN",
    "STEWART_PLUGIN",
    "BuiltinMechanism",
    "PublishedCounts",
    "dual_panda_mechanism",
    "get_mechanism",
    "get_study_defaults",
    "mechanism_names",
    "mechanism_plugin",
    "register_mechanism",
    "stewart_mechanism",
]
