"""Built-in mechanisms by name, and mechanism files by path.

A built-in is a :class:`BuiltinMechanism`: its name, a builder taking numeric
parameters (see :mod:`dualarm_opt.mechanism.parameters`), their defaults,
optionally the counts its source publishes, which the ``schemes`` command
prints beside the computed ones, and its study defaults
(:class:`~dualarm_opt.mechanism.study_defaults.StudyDefaults`), which
:func:`get_study_defaults` gives by name as :func:`get_mechanism` gives the
mechanism. The built-ins come from the entry points of group
``dualarm_opt.mechanisms`` (:mod:`dualarm_opt.plugins`), each naming a
:class:`BuiltinMechanism` of the entry point's name: ``dualarm_opt``'s own
(``dual-panda``, ``paper``, ``stewart``) and any plugin package's. One of this
process only is added by :func:`register_mechanism`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.mechanism.file import load_mechanism, load_study_defaults
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.study_defaults import StudyDefaults
from dualarm_opt.plugins import Registry, what


@dataclass(frozen=True)
class PublishedCounts:
    """Enumeration counts a built-in's source publishes for its reference configuration.

    Attributes
    ----------
    source
        Who publishes them, as printed (``"paper"``).
    valid_count
        Valid passive sets (rank 6 (k - 1) for k limbs).
    split
        The actuators per limb of its balanced schemes, as text (``"4"``).
    balanced_count
        Valid balanced schemes at that split.
    min_score
        The score threshold of its candidates.
    candidate_count
        Balanced schemes scoring at least ``min_score``.
    """

    source: str
    valid_count: int
    split: str
    balanced_count: int
    min_score: int
    candidate_count: int


@dataclass(frozen=True)
class BuiltinMechanism:
    """One registered built-in mechanism.

    Attributes
    ----------
    name
        Its name on the command line and in sweep specs.
    build
        The mechanism with some numeric parameters changed (the others keep
        their defaults; the values are already checked).
    parameters
        The numeric parameters and their defaults (lengths in mm).
    published
        Counts its source publishes, if any.
    defaults
        How a study of it runs when its caller names nothing (the same for
        every value of its parameters).
    """

    name: str
    build: Callable[[Mapping[str, float]], Mechanism]
    parameters: Callable[[], dict[str, float]]
    published: PublishedCounts | None = None
    defaults: StudyDefaults = field(default_factory=StudyDefaults)


def mechanism_plugin(name: str, loaded: object) -> BuiltinMechanism:
    """``loaded``, the object of the entry point ``name``, as a built-in.

    Raises
    ------
    TypeError
        Unless it is a :class:`BuiltinMechanism` named ``name``.
    """
    if not isinstance(loaded, BuiltinMechanism):
        raise TypeError(f"it must name a BuiltinMechanism, got {what(loaded)}")
    if loaded.name != name:
        raise TypeError(f"its BuiltinMechanism is named {loaded.name!r}, not {name!r}")
    return loaded


#: The built-in mechanisms by name (a read-only mapping): the entry points of group
#: ``dualarm_opt.mechanisms``, loaded on first read, then those of
#: :func:`register_mechanism`.
BUILTIN_MECHANISMS: Registry[BuiltinMechanism] = Registry("mechanism", mechanism_plugin)


def register_mechanism(builtin: BuiltinMechanism) -> None:
    """Make ``builtin`` available by name in this process (:func:`.get_mechanism`, the CLI).

    A package's built-in reaches every process (a sweep's workers, the
    command line) as an entry point instead (see :mod:`dualarm_opt.plugins`).

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidParameterError
        When a built-in of that name is registered already.
    """
    BUILTIN_MECHANISMS.add(builtin.name, builtin, "register_mechanism")


def mechanism_names() -> list[str]:
    """What a mechanism may be named: the built-ins, then ``FILE.toml``."""
    return [*BUILTIN_MECHANISMS, "FILE.toml"]


def get_mechanism(spec: str | Path) -> Mechanism:
    """A built-in mechanism by name (see :data:`BUILTIN_MECHANISMS`) or a file ``FILE.toml``."""
    if str(spec) in BUILTIN_MECHANISMS:
        return BUILTIN_MECHANISMS[str(spec)].build({})
    if str(spec).endswith(".toml"):
        return load_mechanism(spec)
    raise UnknownNameError("mechanism", str(spec), mechanism_names())


def get_study_defaults(spec: str | Path) -> StudyDefaults:
    """The study defaults of the mechanism :func:`get_mechanism` gives for ``spec``.

    A built-in's :attr:`BuiltinMechanism.defaults`, or the ``[selection]``
    table of a file ``FILE.toml``
    (:func:`~dualarm_opt.mechanism.file.load_study_defaults`).

    >>> get_study_defaults("paper").reference_configuration
    'paper-initial'
    """
    if str(spec) in BUILTIN_MECHANISMS:
        return BUILTIN_MECHANISMS[str(spec)].defaults
    if str(spec).endswith(".toml"):
        return load_study_defaults(spec)
    raise UnknownNameError("mechanism", str(spec), mechanism_names())
