"""The argparse types of the options: one value each, checked as it is parsed.

A bad value ends with argparse's one line, ``argument --OPTION: ...``, and
exit code 2.
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable

from dualarm_opt.checks import positive_float
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.physics.statics import MAX_PAYLOAD_KG
from dualarm_opt.trajectory import check_duration


def split_counts(text: str) -> int | tuple[int, ...]:
    """An argparse type: ``4`` (every limb) or ``4,3`` (one count per limb)."""
    try:
        counts = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs a count or comma-separated counts per limb, "
                                         f"got {text!r}") from None
    if min(counts) < 0:
        raise argparse.ArgumentTypeError(f"counts must be >= 0, got {text}")
    return counts[0] if len(counts) == 1 else counts


def int_in(minimum: int, maximum: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer within [minimum, maximum], with a message saying so."""
    bound = f">= {minimum}" if maximum is None else f"between {minimum} and {maximum}"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < minimum or (maximum is not None and value > maximum):
            raise argparse.ArgumentTypeError(f"must be {bound}, got {value}")
        return value

    return parse


def finite(allow_zero: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite number > 0, or >= 0 with ``allow_zero``."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        try:
            return positive_float("the value", value, allow_zero=allow_zero)
        except InvalidParameterError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def payload_mass(text: str) -> float:
    """An argparse type: a payload's mass [kg], from 0 to ``MAX_PAYLOAD_KG``."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0 <= value <= MAX_PAYLOAD_KG:
        raise argparse.ArgumentTypeError(f"must be a mass from 0 to {MAX_PAYLOAD_KG:g} kg, "
                                         f"got {text}")
    return value


def bounded(maximum: float, unit: str) -> Callable[[str], float]:
    """An argparse type: a finite number from 0 to ``maximum`` [``unit``]."""

    def parse(text: str) -> float:
        value = finite(allow_zero=True)(text)
        if value > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum:g} {unit}, got {text}: "
                                             "a unit mistake?")
        return value

    return parse


_UNSIGNED = r"(?:\d+\.?\d*(?:e[-+]?\d+)?|\.\d+(?:e[-+]?\d+)?|inf(?:inity)?|nan)"
#: What argparse takes for a negative number, not an option: ``-2``, ``-1e-3`` and the
#: comma-separated lists of ``--payload-com-mm -10,0,5`` and ``--payload-inertia-kg-m2
#: -1,1,1`` (argparse's own pattern knows only ``-2`` and ``-.5``; the options of these
#: parsers never look like numbers).
NEGATIVE_NUMBERS = re.compile(rf"^-{_UNSIGNED}(?:,[-+]?{_UNSIGNED})*$", re.IGNORECASE)


def duration(text: str) -> float:
    """An argparse type: a duration [s] in the range of :func:`.check_duration`."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    try:
        return check_duration("the value", value)
    except InvalidParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
