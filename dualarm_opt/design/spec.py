"""A design specification file (TOML), read and checked before any work.

Every key::

    mechanism = "paper"             # a built-in name or a mechanism file (relative to the spec)
    trajectories = ["z0"]           # names or trajectory files (relative to the spec)
    scheme = [1, 2, 3, 4, 9, 11, 13, 14]   # actuated joints, 1-based across the mechanism,
                                    #   or "candidates": every candidate optimised and ranked
    objective = "q_paper"           # q_paper, rms_torque or peak_torque
    starts = 8                      # optional: multi-start points (default 8, at most 100)
    seed = 0                        # optional: seed of the starts after the first
    payload_kg = 50.0               # optional: the payload (the load objectives)

    [parameters.l2_mm]              # one table per design parameter
    lower = 100.0
    upper = 400.0
    start = 200.0                   # optional: the first start's value

    [constraints]                   # optional
    min_margin = 0.005              # least singularity margin along the paths
    limit_margin = 0.01             # distance kept from the joint limits [rad] or [mm]

``starts`` is at most :data:`MAX_STARTS`: one start of the paper's robot on
``z0`` takes about 10 s (tracking and NLP, one process on a 2-core machine),
so 100 take about 17 min in one process (with ``scheme = "candidates"``, that
per candidate); a larger number is refused when the spec is read.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dualarm_opt.checks import is_real, key_problem
from dualarm_opt.design.objectives import DESIGN_OBJECTIVES
from dualarm_opt.design.parametric import DesignParameterError
from dualarm_opt.exceptions import DualArmOptError
from dualarm_opt.files import read_toml
from dualarm_opt.mechanism import BUILTIN_MECHANISMS
from dualarm_opt.mechanism.parameters import mechanism_parameters
from dualarm_opt.physics.statics import Payload
from dualarm_opt.trajectory import Trajectory, get_trajectory

REQUIRED_KEYS = ("mechanism", "trajectories", "scheme", "objective", "parameters")
OPTIONAL_KEYS = ("starts", "seed", "payload_kg", "constraints")
CONSTRAINT_KEYS = ("min_margin", "limit_margin")


#: Most starts a spec may ask for (``starts``; about 10 s each, module docstring).
MAX_STARTS = 100


class DesignSpecError(DesignParameterError):
    """A design spec file is malformed or names something that does not exist."""


@dataclass(frozen=True)
class DesignSpec:
    """A checked design specification (the arguments of :func:`~dualarm_opt.design.design`)."""

    mechanism: str | Path
    trajectories: tuple[Trajectory, ...]
    scheme: tuple[int, ...] | None  # None: every candidate
    objective: str
    parameters: dict[str, tuple[float, float]]
    start: dict[str, float]
    starts: int
    seed: int
    payload: Payload | None
    min_margin: float | None
    limit_margin: float


def load_design_spec(path: str | Path) -> DesignSpec:
    """Read and check a design spec; errors name the file and the key."""
    file = Path(path)
    data = read_toml(file, "design spec", DesignSpecError)
    try:
        return design_spec(data, file.resolve().parent)
    except DualArmOptError as exc:
        raise DesignSpecError(f"{file}: {exc}") from None


def design_spec(data: Mapping[str, Any], folder: Path) -> DesignSpec:
    """A :class:`.DesignSpec` from parsed TOML; relative paths are taken in ``folder``."""
    _keys(data, REQUIRED_KEYS, OPTIONAL_KEYS, "")
    mechanism = _mechanism(data["mechanism"], folder)
    payload = None
    if "payload_kg" in data:
        if not (is_real(data["payload_kg"]) and data["payload_kg"] > 0):
            raise DesignSpecError(f"payload_kg must be a positive number, got "
                                  f"{data['payload_kg']!r}")
        payload = Payload(mass_kg=float(data["payload_kg"]))
    return _settings(data, mechanism, _trajectories(data["trajectories"], folder),
                     _scheme(data["scheme"]), payload)


#: The keys of a study's ``[design]`` table (:func:`study_design_spec`).
STUDY_DESIGN_KEYS = ("objective", "parameters", "starts", "seed", "constraints")


def study_design_spec(table: Mapping[str, Any], mechanism: str | Path,
                      payload: Payload | None) -> DesignSpec:
    """A study's ``[design]`` table as a spec of every candidate, with no trajectory yet.

    The table holds :data:`STUDY_DESIGN_KEYS` (``objective`` and ``parameters``
    required, as in a design spec); the study gives the mechanism and the
    payload, and then its path and recommended scheme
    (a ``dataclasses.replace`` of ``trajectories`` and ``scheme``).
    """
    _keys(table, ("objective", "parameters"), STUDY_DESIGN_KEYS[2:], "design")
    return _settings(table, mechanism, (), None, payload)


def _settings(data: Mapping[str, Any], mechanism: str | Path,
              trajectories: tuple[Trajectory, ...], scheme: tuple[int, ...] | None,
              payload: Payload | None) -> DesignSpec:
    """The spec of ``data``'s objective, parameters, starts, seed and constraints."""
    objective = data["objective"]
    if not isinstance(objective, str) or objective not in DESIGN_OBJECTIVES:
        raise DesignSpecError(f"objective {objective!r} is unknown; objectives: "
                              f"{', '.join(DESIGN_OBJECTIVES)}")
    bounds, start = _parameters(data["parameters"], mechanism)
    constraints = data.get("constraints", {})
    _keys(constraints, (), CONSTRAINT_KEYS, "constraints")
    if DESIGN_OBJECTIVES[objective].needs_payload and payload is None:
        raise DesignSpecError(f"objective {objective} needs a payload (payload_kg > 0)")
    return DesignSpec(mechanism, trajectories, scheme, objective, bounds, start,
                      _integer(data.get("starts", 8), "starts", 1, MAX_STARTS),
                      _integer(data.get("seed", 0), "seed", 0), payload,
                      _number(constraints.get("min_margin"), "constraints.min_margin"),
                      _number(constraints.get("limit_margin", 0.0), "constraints.limit_margin")
                      or 0.0)


def _keys(table: Any, required: tuple[str, ...], optional: tuple[str, ...], prefix: str) -> None:
    if not isinstance(table, Mapping):
        raise DesignSpecError(f"{prefix or 'the spec'} must be a table")
    problem = key_problem(table, required, optional)
    if problem is not None:
        raise DesignSpecError(f"{prefix}: {problem}" if prefix else problem)


def _mechanism(value: Any, folder: Path) -> str | Path:
    if not isinstance(value, str) or not value:
        raise DesignSpecError(f"mechanism must be a built-in name or a file, got {value!r}")
    if value in BUILTIN_MECHANISMS:
        return value
    file = folder / value
    if not file.is_file():
        raise DesignSpecError(f"mechanism {value!r} is neither a built-in "
                              f"({', '.join(BUILTIN_MECHANISMS)}) nor a file")
    return file


def _parameters(table: Any, mechanism: str | Path) -> tuple[dict[str, tuple[float, float]],
                                                           dict[str, float]]:
    if not isinstance(table, Mapping) or not table:
        raise DesignSpecError("parameters must hold one table per design parameter, "
                              "[parameters.NAME] with lower and upper")
    known = mechanism_parameters(mechanism)
    bounds, start = {}, {}
    for name, entry in table.items():
        if name not in known:
            raise DesignSpecError(f"parameters.{name}: the mechanism has no parameter {name!r}; "
                                  f"its parameters: {', '.join(known)}")
        _keys(entry, ("lower", "upper"), ("start",), f"parameters.{name}")
        lower = _number(entry["lower"], f"parameters.{name}.lower")
        upper = _number(entry["upper"], f"parameters.{name}.upper")
        if not lower < upper:  # type: ignore[operator]
            raise DesignSpecError(f"parameters.{name}: lower {lower:g} must be below upper "
                                  f"{upper:g}")
        bounds[name] = (float(lower), float(upper))  # type: ignore[arg-type]
        if "start" in entry:
            value = _number(entry["start"], f"parameters.{name}.start")
            if not lower <= value <= upper:  # type: ignore[operator]
                raise DesignSpecError(f"parameters.{name}.start {value:g} is outside "
                                      f"[{lower:g}, {upper:g}]")
            start[name] = float(value)  # type: ignore[arg-type]
    return bounds, start


def _trajectories(value: Any, folder: Path) -> tuple[Trajectory, ...]:
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise DesignSpecError("trajectories must be a non-empty list of names or files")
    out = []
    for entry in value:
        local = folder / entry
        out.append(get_trajectory(str(local) if local.is_file() else entry))
    return tuple(out)


def _scheme(value: Any) -> tuple[int, ...] | None:
    if value == "candidates":
        return None
    if not (isinstance(value, list) and value
            and all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise DesignSpecError(f"scheme must be a list of 1-based joint numbers or "
                              f"\"candidates\", got {value!r}")
    return tuple(value)


def _integer(value: Any, key: str, minimum: int, maximum: int | None = None) -> int:
    """``value`` if it is an integer from ``minimum`` to ``maximum`` (None: no upper bound)."""
    if not (isinstance(value, int) and not isinstance(value, bool) and value >= minimum):
        raise DesignSpecError(f"{key} must be an integer >= {minimum}, got {value!r}")
    if maximum is not None and value > maximum:
        raise DesignSpecError(f"{key} must be at most {maximum}, got {value}")
    return value


def _number(value: Any, key: str) -> float | None:
    if value is None:
        return None
    if not is_real(value) or value != value or abs(value) == float("inf"):
        raise DesignSpecError(f"{key} must be a finite number, got {value!r}")
    return float(value)
