"""Numeric parameters of mechanisms, for design studies: names, defaults, and a builder.

Each built-in declares its own (:class:`~dualarm_opt.mechanism.builtins.registry.BuiltinMechanism`):

- ``stewart``: the arguments of
  :func:`~dualarm_opt.mechanism.builtins.stewart.stewart_mechanism`:
  ``base_radius_mm``, ``platform_radius_mm``, ``height_mm``, ``stroke`` (a fraction).
- ``dual-panda`` and any mechanism file ``FILE.toml``: for each limb ``NAME``,
  its base position ``NAME.base_x_mm``, ``NAME.base_y_mm``, ``NAME.base_z_mm``
  (world frame) and grasp position ``NAME.grasp_x_mm`` ... (platform frame).
- ``paper``: the lengths ``l1_mm``, ``m_mm``, ``l2_mm``, ``l3_mm``
  (:class:`~dualarm_opt.paper.robot.RobotParameters`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError
from dualarm_opt.mechanism.builtins import BUILTIN_MECHANISMS, mechanism_names
from dualarm_opt.mechanism.file import file_parameters, load_mechanism
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.units import MAX_DISTANCE_MM


def mechanism_parameters(spec: str | Path) -> dict[str, float]:
    """The numeric parameters of a built-in mechanism or mechanism file, with their defaults."""
    name = str(spec)
    if name in BUILTIN_MECHANISMS:
        return BUILTIN_MECHANISMS[name].parameters()
    if name.endswith(".toml"):
        return file_parameters(spec)
    raise UnknownNameError("mechanism", name, mechanism_names())


#: Largest magnitude of a length or position parameter (``*_mm``): 1 km
#: (:data:`~dualarm_opt.units.MAX_DISTANCE_MM`). A larger value is a unit mistake.
MAX_LENGTH_MM = MAX_DISTANCE_MM


def check_parameters(spec: str | Path, parameters: Mapping[str, float]) -> dict[str, float]:
    """``parameters`` as floats, each a parameter of ``spec`` and a finite number.

    Lengths and positions (names ending in ``_mm``) lie within
    :data:`MAX_LENGTH_MM` of zero.
    """
    known = mechanism_parameters(spec)
    values: dict[str, float] = {}
    for name, value in parameters.items():
        if name not in known:
            raise UnknownNameError(f"parameter of mechanism {str(spec)!r}", name, known)
        if not (is_real(value) and np.isfinite(value)):
            raise InvalidParameterError(f"mechanism parameter {name} must be a finite number, "
                                        f"got {value!r}")
        if name.endswith("_mm") and abs(value) > MAX_LENGTH_MM:
            raise InvalidParameterError(f"mechanism parameter {name} must lie within "
                                        f"{MAX_LENGTH_MM:g} mm of 0, got {value!r}")
        values[name] = float(value)
    return values


def build_mechanism(spec: str | Path, parameters: Mapping[str, float] | None = None) -> Mechanism:
    """The mechanism ``spec`` (built-in name or file) with some parameters changed.

    Parameters not named keep their defaults; an unknown name is an
    :class:`~dualarm_opt.exceptions.UnknownNameError` listing the known ones,
    an inadmissible value (a negative length) an
    :class:`~dualarm_opt.exceptions.InvalidParameterError`.
    """
    values = check_parameters(spec, parameters or {})
    if str(spec) in BUILTIN_MECHANISMS:
        return BUILTIN_MECHANISMS[str(spec)].build(values)
    return load_mechanism(spec, values)
