"""The values the commands build from their options: names, payloads, motors, weights, PSO settings.

Checked before any work; a bad one raises :class:`CliError`, whose one line
names the option.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from dualarm_opt.exceptions import DualArmOptError, InvalidParameterError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.statics import Payload
from dualarm_opt.schemes import passive_count


class CliError(DualArmOptError):
    """A command-line argument is invalid."""


def name_list(text: str, option: str) -> tuple[str, ...]:
    """The comma-separated names of ``option``, at least one."""
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise CliError(f"{option} needs at least one name")
    return names


def _numbers(text: str, option: str, count: int | None = None) -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise CliError(f"{option} needs comma-separated numbers, got {text!r}") from None
    if count is not None and len(values) != count:
        raise CliError(f"{option} needs {count} comma-separated numbers, got {text!r}")
    if not all(np.isfinite(values)):
        raise CliError(f"{option} needs finite numbers, got {text!r}")
    return values


def payload_of(args: argparse.Namespace) -> Payload | None:
    """The payload of ``--payload-kg`` and ``--payload-com-mm``, or None without a mass."""
    if args.payload_kg is None:
        for option in ("payload_com_mm", "payload_inertia_kg_m2"):
            if getattr(args, option, None) is not None:
                raise CliError(f"--{option.replace('_', '-')} needs --payload-kg")
        return None
    x, y, z = (_numbers(args.payload_com_mm, "--payload-com-mm", 3) if args.payload_com_mm
               else (0.0, 0.0, 0.0))
    text = getattr(args, "payload_inertia_kg_m2", None)
    inertia = None if text is None else _inertia(text, "--payload-inertia-kg-m2")
    if inertia is not None and args.payload_kg == 0 and np.any(inertia):
        raise CliError("--payload-inertia-kg-m2 needs a mass: with --payload-kg 0 there is no "
                       "body to turn (a body without mass has no rotational inertia)")
    try:
        if inertia is None:
            return Payload(mass_kg=args.payload_kg, com_mm=(x, y, z))
        return Payload(mass_kg=args.payload_kg, com_mm=(x, y, z), inertia_kg_m2=inertia)
    except InvalidParameterError as exc:
        option = "--payload-inertia-kg-m2" if "inertia" in str(exc) else "--payload-com-mm"
        raise CliError(f"{option}: {exc}") from None


def _inertia(text: str, option: str) -> tuple[tuple[float, ...], ...]:
    """``IXX,IYY,IZZ[,IXY,IXZ,IYZ]`` [kg m^2] as a symmetric 3 x 3 tensor."""
    values = _numbers(text, option)
    if len(values) not in (3, 6):
        raise CliError(f"{option} needs IXX,IYY,IZZ or IXX,IYY,IZZ,IXY,IXZ,IYZ, got {text!r}")
    ixx, iyy, izz, ixy, ixz, iyz = (*values, 0.0, 0.0, 0.0)[:6]
    return ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))


def motors_of(args: argparse.Namespace) -> Motors | None:
    """The motors of ``--motor-mass-kg`` and ``--rotor-inertia-kg-m2``, or None without them."""
    if args.motor_mass_kg is None and args.rotor_inertia_kg_m2 is None:
        return None
    return Motors(mass_kg=args.motor_mass_kg or 0.0,
                  rotor_inertia_kg_m2=args.rotor_inertia_kg_m2 or 0.0)


def weights_of(text: str) -> dict[str, float]:
    """``name=weight,name=weight`` as a mapping."""
    weights: dict[str, float] = {}
    for item in (i.strip() for i in text.split(",") if i.strip()):
        name, sep, value = item.partition("=")
        if not sep:
            raise CliError(f"--weights needs NAME=WEIGHT items, got {item!r}")
        weights[name.strip()] = _numbers(value, f"--weights {name.strip()}", 1)[0]
    return weights


def pso_options(args: argparse.Namespace) -> dict[str, dict[str, Any]]:
    """The PSO settings given on the command line, as ``solver_options`` (empty: defaults)."""
    pso: dict[str, Any] = {}
    if args.pso_particles is not None:
        pso["n_particles"] = args.pso_particles
    if args.pso_iterations is not None:
        pso["iterations"] = args.pso_iterations
    if args.pso_tolerance_mm is not None:
        pso["position_tol_mm"] = args.pso_tolerance_mm
    return {"pso": pso} if pso else {}


def scheme_joints(args: argparse.Namespace, mechanism: Mechanism) -> tuple[int, ...] | None:
    """The joints of ``--scheme`` (None without it): one scheme's actuated joints, 1-based."""
    if args.scheme is None:
        return None
    needed = (f"the {mechanism.n_joints - passive_count(mechanism)} actuated joint numbers "
              f"of one scheme (1-{mechanism.n_joints}, separated by spaces or commas)")
    try:
        joints = tuple(int(j) for j in args.scheme.replace(",", " ").split())
    except ValueError:
        raise CliError(f"--scheme needs {needed}; got {args.scheme!r}") from None
    if not joints:
        raise CliError(f"--scheme is empty: it needs {needed}")
    return joints
