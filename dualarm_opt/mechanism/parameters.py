"""Numeric parameters of mechanisms, for design studies: names, defaults, and a builder.

- ``paper``: the lengths of :class:`~dualarm_opt.mechanism.paper.RobotParameters`:
  ``l1_mm``, ``m_mm``, ``l2_mm``, ``l3_mm``.
- ``stewart``: the arguments of :func:`~dualarm_opt.mechanism.stewart.stewart_mechanism`:
  ``base_radius_mm``, ``platform_radius_mm``, ``height_mm``, ``stroke`` (a fraction).
- ``dual-panda`` and any mechanism file ``FILE.toml``: for each limb ``NAME``,
  its base position ``NAME.base_x_mm``, ``NAME.base_y_mm``, ``NAME.base_z_mm``
  (world frame) and grasp position ``NAME.grasp_x_mm`` ... (platform frame).
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from dataclasses import fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError
from dualarm_opt.mechanism.builtins import BUILTIN_MECHANISMS
from dualarm_opt.mechanism.dual_panda import dual_panda_file, dual_panda_mechanism
from dualarm_opt.mechanism.file import file_parameters, load_mechanism
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.paper import RobotParameters, paper_mechanism
from dualarm_opt.mechanism.stewart import stewart_mechanism


def _paper_defaults() -> dict[str, float]:
    default = RobotParameters()
    return {f.name: float(getattr(default, f.name)) for f in fields(RobotParameters)
            if f.name.endswith("_mm")}


def _stewart_defaults() -> dict[str, float]:
    return {name: float(p.default)
            for name, p in inspect.signature(stewart_mechanism).parameters.items()}


def mechanism_parameters(spec: str | Path) -> dict[str, float]:
    """The numeric parameters of a built-in mechanism or mechanism file, with their defaults."""
    name = str(spec)
    if name == "paper":
        return _paper_defaults()
    if name == "stewart":
        return _stewart_defaults()
    if name == "dual-panda":
        with dual_panda_file() as path:
            return file_parameters(path)
    if name.endswith(".toml"):
        return file_parameters(spec)
    raise UnknownNameError("mechanism", name, [*BUILTIN_MECHANISMS, "FILE.toml"])


#: Largest magnitude of a length or position parameter (``*_mm``): 1 km. A larger
#: value is a unit mistake and would overflow the kinematics.
MAX_LENGTH_MM = 1e6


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
    name = str(spec)
    if name == "paper":
        lengths: dict[str, Any] = values
        return paper_mechanism(replace(RobotParameters(), **lengths))
    if name == "stewart":
        return stewart_mechanism(**values)
    if name == "dual-panda":
        return dual_panda_mechanism(values)
    return load_mechanism(spec, values)
