"""Units: the library works in mm and rad; URDF, the statics and the dynamics use SI (m).

An independent joint's value is in rad (a revolute or continuous joint) or in
mm (a prismatic one): :func:`joint_unit`. An actuator's figures have the
units of its kind (:class:`ActuatorUnits`, :func:`actuator_units`): a revolute
actuator's load in N m, its rate in rad/s and its acceleration variance in
rad^2/s^4; a prismatic one's in N, m/s (the statics and the dynamics convert
to SI) and mm^2/s^4 (the variance of its joint's values, which are in mm).
No figure takes a maximum across the two kinds.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

#: Millimetres per metre.
MM_PER_M = 1000.0
#: Standard gravity [m/s^2]; it acts along -Z of the world.
GRAVITY_M_S2 = 9.80665
#: Largest distance anywhere in a model [mm]: 1 km (a length, a position, a
#: trajectory's coordinate); a larger one is a unit mistake and overflows the kinematics.
MAX_DISTANCE_MM = 1e6


def joint_unit(prismatic: bool) -> str:
    """The unit of an independent joint's value: ``"mm"`` for a prismatic joint, else ``"rad"``."""
    return "mm" if prismatic else "rad"


@dataclass(frozen=True)
class ActuatorUnits:
    """The units of one kind of actuator's figures.

    Attributes
    ----------
    kind
        ``"revolute"`` or ``"prismatic"``.
    load
        Its force: ``"N m"`` (a torque) or ``"N"``.
    speed
        Its rate in SI units: ``"rad/s"`` or ``"m/s"``.
    variance
        The sample variance of its joint's acceleration, in the joint's own
        unit: ``"rad^2/s^4"`` or ``"mm^2/s^4"``.
    """

    kind: str
    load: str
    speed: str
    variance: str


#: A revolute actuator's units.
REVOLUTE_UNITS = ActuatorUnits("revolute", "N m", "rad/s", "rad^2/s^4")
#: A prismatic actuator's units.
PRISMATIC_UNITS = ActuatorUnits("prismatic", "N", "m/s", "mm^2/s^4")


def actuator_units(prismatic: bool) -> ActuatorUnits:
    """The units of an actuator: :data:`PRISMATIC_UNITS` or :data:`REVOLUTE_UNITS`."""
    return PRISMATIC_UNITS if prismatic else REVOLUTE_UNITS


def unit_suffix(unit: str) -> str:
    """A unit as the end of a column name or a JSON key.

    Examples
    --------
    >>> [unit_suffix(u) for u in ("N m", "rad^2/s^4", "m/s", "1")]
    ['N_m', 'rad2_s4', 'm_s', '1']
    """
    return unit.replace("^", "").replace("/", "_").replace(" ", "_")


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def unit_text(unit: str) -> str:
    """A unit as a reader writes it, its powers raised.

    Examples
    --------
    >>> unit_text("rad^2/s^4 + mm^2/s^4")
    'rad²/s⁴ + mm²/s⁴'
    """
    return re.sub(r"\^(-?\d+)", lambda m: m.group(1).translate(_SUPERSCRIPTS), unit)
