"""A scheme's actuators by kind: a peak or an RMS is taken over one kind at a time.

A revolute actuator's load is a torque [N m] and its rate an angular speed
[rad/s]; a prismatic actuator's load is a force [N] and its rate a linear
speed [m/s] (:func:`~dualarm_opt.units.actuator_units`). The two are
different quantities, so a figure over a scheme's actuators (a peak, an RMS)
is taken over the actuators of one kind: the ``*_torque`` figures and
``peak_speed`` over the revolute ones, the ``*_force`` figures and
``peak_linear_speed`` over the prismatic ones. A scheme without an actuator
of a kind has 0 for that kind's figures (nothing of that kind to size), or
infinity where its loads are infinite (a scheme singular at a point, whose
loads are unbounded there, ranks last on every load). Powers [W] and
energies [J] are the same quantity for both kinds and add up across them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.schemes import InputScheme
from dualarm_opt.units import joint_unit

#: A boolean array: per actuator, whether it is prismatic.
BoolArray = np.ndarray[Any, np.dtype[np.bool_]]
#: The two kinds of actuator, in the order the reports give them.
ACTUATOR_KINDS = ("revolute", "prismatic")


def actuator_kinds(prismatic: ArrayLike | None, n_actuators: int) -> BoolArray:
    """Per actuator, whether it is prismatic (n_actuators,); None: every actuator is revolute."""
    if prismatic is None:
        return np.zeros(n_actuators, dtype=bool)
    flags = np.asarray(prismatic)
    if flags.shape != (n_actuators,) or flags.dtype != np.bool_:
        raise InvalidInputError(f"prismatic must be {n_actuators} booleans, one per actuator, "
                                f"got shape {flags.shape} of {flags.dtype}")
    return flags


def kind_name(prismatic: bool) -> str:
    """``"prismatic"`` or ``"revolute"``."""
    return ACTUATOR_KINDS[int(bool(prismatic))]


def _none_of_kind(values: FloatArray) -> float:
    """The figure of a kind without actuators: 0, or infinity where ``values`` are infinite."""
    return math.inf if np.isinf(values).any() else 0.0


def peak_of_kind(values: FloatArray, prismatic: BoolArray, kind: bool) -> float:
    """The largest ``|value|`` over the actuators of one kind (the last axis).

    ``kind`` is True for the prismatic actuators, False for the revolute ones;
    without an actuator of the kind, 0 (infinity where a value is infinite).
    """
    chosen = np.abs(np.asarray(values)[..., prismatic == kind])
    return float(chosen.max()) if chosen.size else _none_of_kind(values)


def rms_of_kind(values: FloatArray, prismatic: BoolArray, kind: bool) -> float:
    """The root mean square over the points and the actuators of one kind (as the peak)."""
    chosen = np.asarray(values)[..., prismatic == kind]
    return float(np.sqrt(np.mean(chosen**2))) if chosen.size else _none_of_kind(values)


def scheme_kinds(joint_units: Sequence[str], schemes: Sequence[InputScheme]) -> frozenset[str]:
    """The kinds of actuator (``"revolute"``, ``"prismatic"``) that ``schemes`` have.

    ``joint_units`` gives every independent joint's unit
    (:attr:`~dualarm_opt.mechanism.mechanism.Mechanism.joint_units`): ``"mm"``
    for a prismatic joint.
    """
    prismatic = joint_unit(True)
    return frozenset(kind_name(joint_units[p] == prismatic) for s in schemes for p in s.positions)
