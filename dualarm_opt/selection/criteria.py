"""The criteria a scheme can be ranked by: one registry, each criterion's name, unit and needs.

Every criterion is a :class:`.Criterion` in one registry: its name, unit,
direction, what it needs (the statics along the path, a payload) and how its
value follows for one candidate along one solved path; adding a criterion is
one :func:`register_criterion` call. Some are minimised (the paper's Q,
loads, speeds, power) and some maximised (the singularity margin and the
transmission). Their Pareto set and the recommended scheme are
:mod:`~dualarm_opt.selection.pareto`'s; every candidate's values, rankings
and both, :mod:`~dualarm_opt.selection.criteria_result`'s.

The dynamic criteria (``dyn_*``, ``energy_J``) are infinite for a candidate
whose forces are unbounded along the path (singular at a point, or crossing
an actuation singularity between two,
:class:`~dualarm_opt.physics.singularity.PathSingularity`): they rank it last,
and the JSON gives ``null``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Generic, TypeVar

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import registered_names
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.physics.actuator_kinds import ACTUATOR_KINDS
from dualarm_opt.physics.dynamics import SchemeDynamics
from dualarm_opt.physics.statics import SchemeStatics

_T = TypeVar("_T")


@dataclass(frozen=True)
class CandidatePath:
    """What a criterion's value follows from: one candidate along one solved path.

    Attributes
    ----------
    q_index
        The candidate's Q of eq. (15) [rad^2/s^4, plus mm^2/s^4 for its
        prismatic joints].
    statics
        Its statics along the path, or None when no criterion asked for them.
    dynamics
        Its actuator forces along the timed path, or None when no criterion
        asked for them.
    """

    q_index: float
    statics: SchemeStatics | None = None
    dynamics: SchemeDynamics | None = None


@dataclass(frozen=True)
class Criterion:
    """One criterion: what it is called and measured in, its direction, and how it is computed.

    Attributes
    ----------
    name
        The name the API, the command line and the tables use.
    unit
        Its unit, for tables and axis labels (``"1"`` for a ratio).
    maximised
        True when larger is better, False when smaller is.
    value
        The criterion of one candidate along one path (None where the path
        lacks what it needs, such as the joint rates).
    needs_statics
        Whether the value needs the candidate's statics along the path.
    needs_dynamics
        Whether the value needs the candidate's dynamics along the path.
    needs_payload
        Whether it is computed from the loads, which are all zero without a payload.
    words
        A short name for prose (``"peak torque"``) and a title for an axis
        (``"Peak actuator torque"``); by default both from ``name``.
    kind
        ``"revolute"`` or ``"prismatic"`` for a criterion over the actuators
        of one kind (:mod:`~dualarm_opt.physics.actuator_kinds`: a torque and a
        force are never compared), None for one over every actuator (a ratio,
        a power, an energy, Q).
    counterpart
        For a criterion of one kind, the criterion of the other kind
        (``peak_force`` [N] for ``peak_torque`` [N m]).
    prismatic_unit
        Its unit where the candidates actuate prismatic joints, when that
        differs from ``unit`` (Q adds their variances in mm^2/s^4).
    """

    name: str
    unit: str
    maximised: bool
    value: Callable[[CandidatePath], float | None] = field(repr=False)
    needs_statics: bool = True
    needs_payload: bool = False
    needs_dynamics: bool = False
    words: tuple[str, str] | None = None
    kind: str | None = None
    counterpart: str | None = None
    prismatic_unit: str | None = None

    def __post_init__(self) -> None:
        """Check the kind: one of :data:`~dualarm_opt.physics.actuator_kinds.ACTUATOR_KINDS`."""
        if self.kind is not None and self.kind not in ACTUATOR_KINDS:
            raise InvalidParameterError(f"criterion {self.name!r}: kind must be one of "
                                        f"{', '.join(ACTUATOR_KINDS)} or None, got {self.kind!r}")

    def unit_for(self, prismatic: bool) -> str:
        """Its unit where some candidates actuate a prismatic joint (``prismatic``), or none."""
        return self.prismatic_unit if prismatic and self.prismatic_unit else self.unit

    @property
    def short_name(self) -> str:
        """The criterion in a few words, for prose and legends."""
        return self.words[0] if self.words else self.name.replace("_", " ")

    @property
    def title(self) -> str:
        """The criterion as the title of an axis, without its unit."""
        return self.words[1] if self.words else self.name.replace("_", " ").capitalize()


_REGISTRY: dict[str, Criterion] = {}
#: Every registered criterion by name, in registration order (read-only).
CRITERION_REGISTRY: Mapping[str, Criterion] = MappingProxyType(_REGISTRY)


def register_criterion(criterion: Criterion) -> Criterion:
    """Add ``criterion`` to :data:`CRITERION_REGISTRY` (a name is registered once)."""
    if criterion.name in _REGISTRY:
        raise InvalidParameterError(f"criterion {criterion.name!r} is already registered")
    _REGISTRY[criterion.name] = criterion
    return criterion


def _of_statics(read: Callable[[SchemeStatics], float | None]
                ) -> Callable[[CandidatePath], float | None]:
    """A criterion's value read from the candidate's statics along the path."""
    return lambda path: None if path.statics is None else read(path.statics)


#: The criterion that is the paper's index Q (eq. 15), the one a selection always ranks.
Q_CRITERION = "q_paper"

register_criterion(Criterion(Q_CRITERION, "rad^2/s^4", False, lambda path: path.q_index,
                             needs_statics=False, words=("Q", "Q, summed acceleration variance"),
                             prismatic_unit="rad^2/s^4 + mm^2/s^4"))
register_criterion(Criterion("singularity_margin", "1", True,
                             _of_statics(lambda s: s.min_singularity_margin),
                             words=("singularity margin", "Singularity margin")))
register_criterion(Criterion("transmission", "1", True, _of_statics(lambda s: s.min_transmission),
                             words=("transmission", "Transmission index")))


def _pair(names: tuple[str, str], units: tuple[str, str],
          values: tuple[Callable[[CandidatePath], float | None], ...],
          words: tuple[tuple[str, str], tuple[str, str]], *, needs_payload: bool = False,
          needs_dynamics: bool = False) -> None:
    """Register a criterion over the revolute actuators and its counterpart over the prismatic."""
    for k, kind in enumerate(ACTUATOR_KINDS):
        register_criterion(Criterion(
            names[k], units[k], False, values[k], needs_statics=not needs_dynamics,
            needs_payload=needs_payload, needs_dynamics=needs_dynamics, words=words[k],
            kind=kind, counterpart=names[1 - k]))


_pair(("peak_torque", "peak_force"), ("N m", "N"),
      (_of_statics(lambda s: s.peak_torque), _of_statics(lambda s: s.peak_force)),
      (("peak torque", "Peak actuator torque"), ("peak force", "Peak actuator force")),
      needs_payload=True)
_pair(("rms_torque", "rms_force"), ("N m", "N"),
      (_of_statics(lambda s: s.rms_torque), _of_statics(lambda s: s.rms_force)),
      (("rms torque", "RMS actuator torque"), ("rms force", "RMS actuator force")),
      needs_payload=True)
_pair(("peak_speed", "peak_linear_speed"), ("rad/s", "m/s"),
      (_of_statics(lambda s: s.peak_speed), _of_statics(lambda s: s.peak_linear_speed)),
      (("peak speed", "Peak actuator speed"),
       ("peak linear speed", "Peak actuator linear speed")))
register_criterion(Criterion("peak_power", "W", False, _of_statics(lambda s: s.peak_power),
                             needs_payload=True, words=("peak power", "Peak actuator power")))


def _of_dynamics(read: Callable[[SchemeDynamics], float]
                 ) -> Callable[[CandidatePath], float | None]:
    """A criterion's value read from the candidate's dynamics along the path.

    Infinite for a candidate whose forces are unbounded along the path
    (:attr:`~dualarm_opt.physics.dynamics.SchemeDynamics.bounded`: it is
    singular at a point or crosses a singularity between two), so every
    dynamic criterion ranks it last: its sampled forces are not its peak.
    """
    def value(path: CandidatePath) -> float | None:
        if path.dynamics is None:
            return None
        return read(path.dynamics) if path.dynamics.bounded else math.inf

    return value


def _dynamic(name: str, unit: str, read: Callable[[SchemeDynamics], float],
             words: tuple[str, str]) -> Criterion:
    return Criterion(name, unit, False, _of_dynamics(read), needs_statics=False,
                     needs_dynamics=True, words=words)


_pair(("dyn_peak_torque", "dyn_peak_force"), ("N m", "N"),
      (_of_dynamics(lambda d: d.peak_torque), _of_dynamics(lambda d: d.peak_force)),
      (("dynamic peak torque", "Peak actuator torque, dynamic"),
       ("dynamic peak force", "Peak actuator force, dynamic")), needs_dynamics=True)
_pair(("dyn_rms_torque", "dyn_rms_force"), ("N m", "N"),
      (_of_dynamics(lambda d: d.rms_torque), _of_dynamics(lambda d: d.rms_force)),
      (("dynamic rms torque", "Largest RMS actuator torque, dynamic"),
       ("dynamic rms force", "Largest RMS actuator force, dynamic")), needs_dynamics=True)
register_criterion(_dynamic("dyn_peak_power", "W", lambda d: d.peak_power,
                            ("dynamic peak power", "Peak actuator power, dynamic")))
register_criterion(_dynamic("energy_J", "J", lambda d: d.energy_j,
                            ("energy", "Positive work of the actuators")))


class _RegistryView(Mapping[str, _T], Generic[_T]):
    """A read-only mapping of criterion name to one attribute, kept in step with the registry."""

    def __init__(self, attribute: Callable[[Criterion], _T]) -> None:
        self._attribute = attribute

    def __getitem__(self, name: str) -> _T:
        return self._attribute(_REGISTRY[name])

    def __iter__(self) -> Iterator[str]:
        return iter(_REGISTRY)

    def __len__(self) -> int:
        return len(_REGISTRY)

    def __repr__(self) -> str:
        return repr(dict(self))


#: Every criterion and whether it is maximised (True) or minimised (False).
CRITERIA: Mapping[str, bool] = _RegistryView(lambda c: c.maximised)
#: Units of each criterion, for tables and axis labels.
CRITERION_UNITS: Mapping[str, str] = _RegistryView(lambda c: c.unit)


def check_criteria(criteria: Sequence[str]) -> tuple[str, ...]:
    """At least one registered criterion, none twice."""
    return registered_names("criterion", criteria, _REGISTRY)


def needs_statics(criteria: Sequence[str]) -> bool:
    """Whether any of ``criteria`` needs the candidates' statics along the path."""
    return any(_REGISTRY[name].needs_statics for name in check_criteria(criteria))


def needs_dynamics(criteria: Sequence[str]) -> bool:
    """Whether any of ``criteria`` needs the candidates' dynamics along the path."""
    return any(_REGISTRY[name].needs_dynamics for name in check_criteria(criteria))


def check_weights(weights: Mapping[str, float], criteria: Sequence[str]) -> FloatArray:
    """Weights as an array in the order of ``criteria`` (missing ones 0), or an error.

    Every named criterion must be one of ``criteria``; the weights must be
    finite and non-negative, and one of them positive.
    """
    names = check_criteria(criteria)
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise InvalidInputError(f"weights: {unknown[0]!r} is not one of the criteria "
                                f"{', '.join(names)}")
    try:
        w = np.array([float(weights.get(n, 0.0)) for n in names])
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"weights must be numbers: {exc}") from exc
    if np.any(~np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise InvalidInputError("weights must be finite, non-negative, and one of them positive")
    return w


def check_payload_needed(criteria: Sequence[str], has_payload: bool) -> None:
    """A load criterion without a payload is an error: its loads would all be zero."""
    needing = [c for c in criteria if c in _REGISTRY and _REGISTRY[c].needs_payload]
    if needing and not has_payload:
        raise InvalidParameterError(
            f"criterion {needing[0]!r} needs a payload that loads the platform (payload=..., "
            "of a positive mass): without one every actuator load is zero and every scheme "
            "ties", parameter="payload")


def check_actuator_kinds(criteria: Sequence[str], kinds: Collection[str], where: str) -> None:
    """Each criterion of one kind of actuator with an actuator of its kind, and its counterpart.

    ``kinds`` are the kinds of actuator the candidates have (``"revolute"``,
    ``"prismatic"``; :func:`~dualarm_opt.physics.actuator_kinds.scheme_kinds`),
    ``where`` names them in the errors (``"the candidates of stewart"``). A
    criterion over one kind says nothing of the other kind's actuators, and a
    torque [N m] and a force [N] are never compared: where the candidates
    have actuators of both kinds,
    ``peak_torque`` comes with ``peak_force`` (each criterion with its
    :attr:`~Criterion.counterpart`), and a criterion of a kind no candidate
    has is refused (all its values would be 0).
    """
    names = check_criteria(criteria)
    for name in names:
        criterion = _REGISTRY[name]
        if criterion.kind is None or criterion.counterpart is None:
            continue
        other = _REGISTRY[criterion.counterpart]
        if criterion.kind not in kinds:
            raise InvalidParameterError(
                f"criterion {name!r} [{criterion.unit}] is one of {criterion.kind} actuators, and "
                f"{where} have none: use {other.name!r} [{other.unit}]")
        if other.kind in kinds and other.name not in names:
            raise InvalidParameterError(
                f"criterion {name!r} [{criterion.unit}] covers the {criterion.kind} actuators "
                f"only, and {where} also have {other.kind} ones: add {other.name!r} "
                f"[{other.unit}], its counterpart for them (a torque and a force are not "
                "compared)")
