"""Checks of scalar arguments shared by the API: each error names the argument.

Booleans are not numbers here (``True`` is not a length or an iteration
count); numpy integer and floating scalars are.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Collection, Iterable, Sequence
from typing import TypeGuard

import numpy as np

from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError, UnknownNameError

#: Largest number of seeds a study accepts (each seed is a full trajectory solve).
MAX_SEEDS = 10_000


def is_integer(value: object) -> TypeGuard[int]:
    """Whether ``value`` is an integer (numpy integers included), not a bool."""
    return isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)


def is_real(value: object) -> TypeGuard[float]:
    """Whether ``value`` is a real number (numpy scalars included), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def positive_int(name: str, value: object, minimum: int = 1,
                 maximum: int | None = None) -> int:
    """``value`` as an int in [``minimum``, ``maximum``], or :class:`.InvalidParameterError`."""
    if not (is_integer(value) and int(value) >= minimum):
        raise InvalidParameterError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if maximum is not None and int(value) > maximum:
        raise InvalidParameterError(f"{name} must be at most {maximum:,}, got {value!r}")
    return int(value)


def key_problem(table: Collection[str], required: Sequence[str],
                optional: Sequence[str]) -> str | None:
    """What is wrong with a spec table's keys (an unknown or a missing key), or None."""
    unknown = sorted(set(table) - set(required) - set(optional))
    if unknown:
        return f"unknown key {unknown[0]!r}; keys: {', '.join((*required, *optional))}"
    missing = [k for k in required if k not in table]
    return f"key {missing[0]!r} is missing" if missing else None


def positive_float(name: str, value: object, *, allow_zero: bool = False) -> float:
    """``value`` as a finite float > 0 (or >= 0), or :class:`.InvalidParameterError`."""
    number = float(value) if is_real(value) else math.nan
    if not (math.isfinite(number) and (number >= 0 if allow_zero else number > 0)):
        bound = ">= 0" if allow_zero else "> 0"
        raise InvalidParameterError(f"{name} must be a finite number {bound}, got {value!r}")
    return number


def seed_tuple(seeds: Iterable[object], name: str = "seeds") -> tuple[int, ...]:
    """Distinct non-negative integer seeds, at least one and at most :data:`MAX_SEEDS`."""
    values = tuple(seeds)
    if not values:
        raise InvalidParameterError(f"{name}: at least one seed is needed")
    if len(values) > MAX_SEEDS:
        raise InvalidParameterError(f"{name}: at most {MAX_SEEDS} seeds, got {len(values)}")
    checked = tuple(positive_int(f"seed in {name}", s, minimum=0) for s in values)
    if len(set(checked)) != len(checked):
        repeated = sorted({s for s in checked if checked.count(s) > 1})
        raise InvalidParameterError(f"{name}: repeated seed {repeated[0]}")
    return checked


def registered_names(
    kind: str, names: Sequence[str], registry: Collection[str]
) -> tuple[str, ...]:
    """At least one name, each in ``registry``, none twice (``kind``: "solver", "criterion").

    Raises :class:`~dualarm_opt.exceptions.InvalidInputError` for none or a repeated name and
    :class:`~dualarm_opt.exceptions.UnknownNameError`, listing the registry, for an unknown one.
    """
    chosen = tuple(names)
    plural = "criteria" if kind == "criterion" else f"{kind}s"
    if not chosen:
        raise InvalidInputError(f"{plural}: at least one {kind} is needed")
    for name in chosen:
        if name not in registry:
            raise UnknownNameError(kind, name, registry)
    if len(set(chosen)) != len(chosen):
        raise InvalidInputError(f"{plural}: a {kind} is named twice in {', '.join(chosen)}")
    return chosen
