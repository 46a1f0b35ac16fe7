"""Mechanisms described by data: joints, serial limbs, and the closed chain they form.

A :class:`.Mechanism` is built from :class:`.Limb` objects (each a chain of
:class:`.Joint` objects, URDF-like, with mimic joints, each joint carrying its
child link's :class:`.LinkInertia` if it has mass), from a mechanism file
(:func:`.load_mechanism`, TOML with URDF limbs) or by name
(:func:`.get_mechanism`: the built-ins, entry points of group
``dualarm_opt.mechanisms`` such as those of :mod:`dualarm_opt.mechanism.builtins`
and the paper's robot), with numeric parameters changed
(:func:`.build_mechanism`, :func:`.mechanism_parameters`). How a study of a
mechanism runs by default is stated beside it, not in it
(:class:`.StudyDefaults`, :func:`.get_study_defaults`).
"""

from dualarm_opt.mechanism.builtins import (
    BUILTIN_MECHANISMS,
    dual_panda_mechanism,
    get_mechanism,
    get_study_defaults,
    stewart_mechanism,
)
from dualarm_opt.mechanism.file import load_mechanism, load_study_defaults
from dualarm_opt.mechanism.inertia import LinkInertia
from dualarm_opt.mechanism.joint import KINDS, Joint, Mimic
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.mechanism.mechanism import Mechanism, check_mechanism
from dualarm_opt.mechanism.parameters import build_mechanism, mechanism_parameters
from dualarm_opt.mechanism.study_defaults import StudyDefaults

__all__ = [
    "BUILTIN_MECHANISMS",
    "KINDS",
    "Joint",
    "Limb",
    "LinkInertia",
    "Mechanism",
    "Mimic",
    "StudyDefaults",
    "build_mechanism",
    "check_mechanism",
    "dual_panda_mechanism",
    "get_mechanism",
    "get_study_defaults",
    "load_mechanism",
    "load_study_defaults",
    "mechanism_parameters",
    "stewart_mechanism",
]
