"""A sweep specification file (TOML), read and checked before any task is made.

Every key (the documentation's *Design studies at scale* has a worked
example)::

    mechanism = "paper"        # a built-in name or a mechanism file (path relative to the spec)
    trajectories = ["z0"]      # names, files (relative to the spec), or builder tables:
                               #   { builder = "arc", name = "wide", angle_rad = 0.8, ... }
                               #   { builder = "line", start_mm = [...], end_mm = [...] }
    duration_s = 60.0          # optional: retime every trajectory over 60 s, quintic time law
                               #   (default: a file's t_s times, else 100 mm/s)
    solvers = ["exact"]        # registered solver names
    seeds = [0]                # seeds (a deterministic solver runs once, with the first)
    criteria = ["q_paper"]     # criteria, in lexicographic order (docs: Selection on physics)
    payload_kg = 50.0          # optional: the payload's mass [kg] (needed by load criteria)
    payload_com_mm = [0, 0, 0] # optional: its centre of mass in the platform frame [mm]
    payload_inertia_kg_m2 = [1, 1, 1]  # optional: IXX,IYY,IZZ[,IXY,IXZ,IYZ] about it [kg m^2]
    motor_mass_kg = 3.0        # optional: a motor on every actuated joint (dynamic criteria)
    rotor_inertia_kg_m2 = 0.01 # optional: reflected rotor inertia of every revolute actuator
    weights = { q_paper = 1 }  # optional: recommend by weighted sum instead of lexicographic
    tie_rtol = 1e-6            # optional: relative tolerance of ties
    difference = "forward"     # optional: "forward" (the paper's) or "central"

    [parameters]               # optional: mechanism parameters fixed for the whole sweep
    l1_mm = 1100.0

    [axes]                     # swept: mechanism parameters, or payload_kg
    l3_mm = [200.0, 300.0]                        # a list of values
    l2_mm = { start = 150.0, stop = 200.0, num = 2 }   # evenly spaced, both ends included

    [solver_options.pso]       # optional: constructor options per solver
    n_particles = 100

The mechanism parameters are those of
:func:`~dualarm_opt.mechanism.parameters.mechanism_parameters` (for a mechanism file,
quoted names such as ``"left.base_y_mm"``). ``duration_s`` retimes every
trajectory (:func:`~dualarm_opt.timing.retimed`), so its times enter the task
keys; it lies from 1e-6 s to 1e8 s (about 3.2 years,
:func:`~dualarm_opt.trajectory.bounds.check_duration`) and must leave every
time step at least 1e-6 s long (the time resolution). The tasks are the Cartesian
product of the axes, the trajectories, the solvers and the seeds (a
deterministic solver takes the first seed only); each has a stable key, a
hash of everything its result depends on.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.checks import is_real, key_problem, seed_tuple
from dualarm_opt.exceptions import DualArmOptError
from dualarm_opt.files import read_toml
from dualarm_opt.home import at_found_home
from dualarm_opt.mechanism import BUILTIN_MECHANISMS, get_study_defaults
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.mechanism.parameters import check_parameters
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.motion import DIFFERENCES, check_difference
from dualarm_opt.physics.statics import Payload
from dualarm_opt.selection import (
    DEFAULT_TIE_RTOL,
    check_criteria,
    check_payload_needed,
    check_reference_closes,
    check_solver_names,
    check_tie_rtol,
    check_weights,
)
from dualarm_opt.solvers import check_solver_options, make_solver
from dualarm_opt.sweep.spec import MAX_TASKS, PAYLOAD_AXIS, SweepSpec, SweepSpecError
from dualarm_opt.timing import retimed
from dualarm_opt.trajectory import Trajectory, arc, check_duration, get_trajectory, line

#: Every top-level key of a spec; the first five are required.
REQUIRED_KEYS = ("mechanism", "trajectories", "solvers", "seeds", "criteria")


OPTIONAL_KEYS = ("axes", "parameters", "payload_kg", "payload_com_mm", "payload_inertia_kg_m2",
                 "motor_mass_kg", "rotor_inertia_kg_m2", "weights", "tie_rtol",
                 "difference", "duration_s", "solver_options")


#: Trajectory builders of a spec's trajectory tables.
BUILDERS: dict[str, Callable[..., Trajectory]] = {"arc": arc, "line": line}


def load_sweep_spec(path: str | Path) -> SweepSpec:
    """Read and check a sweep spec (TOML); errors name the file and the key.

    Everything is checked here, before any task runs: unknown or missing
    keys, empty axes, unknown mechanism parameters, solver, criterion and
    trajectory names, sizes (:data:`.MAX_TASKS`), and that the first design's
    mechanism builds and takes every solver's options.
    """
    if not isinstance(path, str | Path):
        raise SweepSpecError(f"path must be the path of a sweep spec file (TOML), got "
                             f"{type(path).__name__}")
    file = Path(path)
    data = read_toml(file, "sweep spec", SweepSpecError)
    try:
        return sweep_spec(data, file.resolve().parent, source=str(file))
    except SweepSpecError:
        raise
    except DualArmOptError as exc:
        raise SweepSpecError(f"{file}: {exc}") from None


def sweep_spec(data: Mapping[str, Any], folder: Path, source: str = "") -> SweepSpec:
    """A :class:`.SweepSpec` from parsed TOML ``data``; relative paths are taken in ``folder``."""
    where = source or "sweep spec"
    problem = key_problem(data, REQUIRED_KEYS, OPTIONAL_KEYS)
    if problem is not None:
        raise SweepSpecError(f"{where}: {problem}")
    mechanism = _mechanism(data["mechanism"], folder, where)
    parameters = check_parameters(mechanism, _table(data.get("parameters", {}), "parameters",
                                                    where))
    axes = _axes(data.get("axes", {}), mechanism, parameters, where)
    criteria = check_criteria(_strings(data["criteria"], "criteria", where))
    solvers = check_solver_names(_strings(data["solvers"], "solvers", where))
    options = _table(data.get("solver_options", {}), "solver_options", where)
    for name, table in options.items():
        if name not in solvers:
            raise SweepSpecError(f"{where}: solver_options.{name}: {name!r} is not one of the "
                                 f"solvers {', '.join(solvers)}")
        check_solver_options(name, _table(table, f"solver_options.{name}", where))
    payload_kg = data.get("payload_kg")
    if payload_kg is not None:
        _payload(where, "payload_kg", mass_kg=payload_kg)
    com = data.get("payload_com_mm", [0.0, 0.0, 0.0])
    x, y, z = _payload(where, "payload_com_mm", com_mm=com).com_mm
    if payload_kg is None and "payload_inertia_kg_m2" in data and PAYLOAD_AXIS not in dict(axes):
        raise SweepSpecError(f"{where}: payload_inertia_kg_m2 needs payload_kg")
    inertia = _payload(where, "payload_inertia_kg_m2",
                       inertia_kg_m2=_inertia(data.get("payload_inertia_kg_m2", [0.0] * 3),
                                              where)).inertia_kg_m2
    motors = _motors(data, where)
    masses = dict(axes).get(PAYLOAD_AXIS, (payload_kg or 0.0,))
    try:
        check_payload_needed(criteria, min(masses) > 0)
    except DualArmOptError as exc:  # the spec's key for the payload the message asks for
        message = str(exc).replace("payload=...", "payload_kg")
        raise SweepSpecError(f"{where}: payload_kg: {message}") from None
    weights = data.get("weights")
    if weights is not None:
        check_weights(_table(weights, "weights", where), criteria)
    try:
        difference = check_difference(data.get("difference", "forward"))
        tie_rtol = check_tie_rtol(data.get("tie_rtol", DEFAULT_TIE_RTOL), "tie_rtol")
        duration_s = (None if data.get("duration_s") is None
                      else check_duration("duration_s", data["duration_s"]))
    except DualArmOptError as exc:
        raise SweepSpecError(f"{where}: {exc}") from None
    trajectories = tuple(_trajectory(t, folder, DIFFERENCES[difference], duration_s,
                                     f"{where}: trajectories[{k}]")
                         for k, t in enumerate(_list(data["trajectories"], "trajectories",
                                                     where)))
    names = [t.name for t in trajectories]
    if len(set(names)) != len(names):
        raise SweepSpecError(f"{where}: two trajectories are named "
                             f"{next(n for n in names if names.count(n) > 1)!r}")
    seeds = seed_tuple(_list(data["seeds"], "seeds", where))
    spec = SweepSpec(source, mechanism, axes, parameters, trajectories, solvers, seeds,
                     criteria, None if payload_kg is None else float(payload_kg), (x, y, z),
                     dict(weights) if weights is not None else None, float(tie_rtol),
                     difference, {k: dict(v) for k, v in options.items()}, inertia, motors)
    _check_first_design(spec, where)
    return spec


def _check_first_design(spec: SweepSpec, where: str) -> None:
    """The first design builds, closes at its reference pose and takes every solver's options.

    A file's URDFs load; a platform pose without limb homes gets its home
    found; the candidates' reference configuration must close the chain.
    """
    try:
        mechanism = at_found_home(spec.tasks()[0].mechanism.build())
        check_reference_closes(mechanism, get_study_defaults(spec.mechanism))
    except DualArmOptError as exc:
        raise SweepSpecError(f"{where}: mechanism: {exc}") from None
    for name in spec.solvers:
        options = dict((spec.solver_options or {}).get(name, {}))
        try:
            make_solver(name, LimbModel(mechanism, 0), **options)
        except DualArmOptError as exc:
            key = f"solver_options.{name}" if options else f"solvers: {name}"
            raise SweepSpecError(f"{where}: {key}: {exc}") from None


def _inertia(values: Any, where: str) -> tuple[tuple[float, ...], ...]:
    """``payload_inertia_kg_m2``: [IXX, IYY, IZZ] or [IXX, IYY, IZZ, IXY, IXZ, IYZ]."""
    if not (isinstance(values, list) and len(values) in (3, 6)
            and all(is_real(v) for v in values)):
        raise SweepSpecError(f"{where}: payload_inertia_kg_m2 needs [IXX, IYY, IZZ] or "
                             f"[IXX, IYY, IZZ, IXY, IXZ, IYZ] (numbers), got {values!r}")
    ixx, iyy, izz, ixy, ixz, iyz = (*(float(v) for v in values), 0.0, 0.0, 0.0)[:6]
    return ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))


def _motors(data: Mapping[str, Any], where: str) -> Motors | None:
    """``motor_mass_kg`` and ``rotor_inertia_kg_m2`` as :class:`.Motors`, or None without them."""
    mass, rotor = data.get("motor_mass_kg"), data.get("rotor_inertia_kg_m2")
    if mass is None and rotor is None:
        return None
    try:
        return Motors(mass_kg=0.0 if mass is None else mass,
                      rotor_inertia_kg_m2=0.0 if rotor is None else rotor)
    except DualArmOptError as exc:
        raise SweepSpecError(f"{where}: {exc}") from None


def _payload(where: str, key: str, **values: Any) -> Payload:
    """A :class:`.Payload` of ``values``, its errors naming the spec's ``key``."""
    try:
        return Payload(**values)
    except DualArmOptError as exc:
        message = str(exc).replace("mass_kg", key).replace("com_mm", key)
        raise SweepSpecError(f"{where}: {message}") from None


def _mechanism(value: Any, folder: Path, where: str) -> str:
    if not isinstance(value, str):
        raise SweepSpecError(f"{where}: mechanism must be a built-in name or a file path")
    if value in BUILTIN_MECHANISMS:
        return value
    if not value.endswith(".toml"):
        raise SweepSpecError(f"{where}: unknown mechanism {value!r}; available: "
                             f"{', '.join(BUILTIN_MECHANISMS)}, FILE.toml")
    return str((folder / value).resolve())


def _table(value: Any, key: str, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise SweepSpecError(f"{where}: {key} must be a table")
    return value


def _list(value: Any, key: str, where: str) -> list[Any]:
    if not isinstance(value, list) or not value:
        raise SweepSpecError(f"{where}: {key} must be a non-empty list")
    return value


def _strings(value: Any, key: str, where: str) -> list[str]:
    items = _list(value, key, where)
    if not all(isinstance(v, str) for v in items):
        raise SweepSpecError(f"{where}: {key} must be a list of names")
    return items


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested tables as dotted names (``left.base_y_mm``), a range table kept whole."""
    out: dict[str, Any] = {}
    for name, value in table.items():
        full = f"{prefix}{name}"
        if isinstance(value, dict) and not {"start", "stop", "num"} & set(value):
            out.update(_flatten(value, f"{full}."))
        else:
            out[full] = value
    return out


def _axes(table: Any, mechanism: str, fixed: Mapping[str, float],
          where: str) -> tuple[tuple[str, tuple[float, ...]], ...]:
    axes = []
    for name, value in _flatten(_table(table, "axes", where)).items():
        values = _axis_values(value, f"{where}: axes.{name}")
        if name in fixed:
            raise SweepSpecError(f"{where}: axes.{name} is also fixed in [parameters]")
        if name == PAYLOAD_AXIS:
            for v in values:
                _payload(where, f"axes.{PAYLOAD_AXIS}", mass_kg=v)
        else:
            for v in values:
                check_parameters(mechanism, {name: v})
        axes.append((name, values))
    return tuple(axes)


def _axis_values(value: Any, where: str) -> tuple[float, ...]:
    if isinstance(value, dict):
        unknown = sorted(set(value) - {"start", "stop", "num"})
        if unknown or set(value) != {"start", "stop", "num"}:
            raise SweepSpecError(f"{where}: a range needs exactly the keys start, stop, num")
        num = value["num"]
        if not isinstance(num, int) or isinstance(num, bool) or not 1 <= num <= MAX_TASKS:
            raise SweepSpecError(f"{where}: num must be an integer from 1 to {MAX_TASKS:,}, "
                                 f"got {num!r}")
        if not all(is_real(value[k]) and np.isfinite(value[k]) for k in ("start", "stop")):
            raise SweepSpecError(f"{where}: start and stop must be finite numbers")
        return tuple(np.linspace(float(value["start"]), float(value["stop"]), num).tolist())
    if not isinstance(value, list) or not value:
        raise SweepSpecError(f"{where}: an axis needs a non-empty list of values or a range "
                             "{ start, stop, num }")
    if len(value) > MAX_TASKS:
        raise SweepSpecError(f"{where}: {len(value):,} values; at most {MAX_TASKS:,} tasks are "
                             "accepted")
    if not all(is_real(v) and np.isfinite(v) for v in value):
        raise SweepSpecError(f"{where}: every value must be a finite number")
    if len(set(value)) != len(value):
        raise SweepSpecError(f"{where}: a value appears twice")
    return tuple(float(v) for v in value)


def _trajectory(value: Any, folder: Path, min_points: int, duration_s: float | None,
                where: str) -> Trajectory:
    """The trajectory ``value`` of the spec, retimed over ``duration_s`` [s] if given."""
    trajectory = _given_trajectory(value, folder, min_points, where)
    if duration_s is None:
        return trajectory
    try:
        return retimed(trajectory, duration_s)
    except DualArmOptError as exc:
        raise SweepSpecError(f"{where}: duration_s: {exc}") from None


def _given_trajectory(value: Any, folder: Path, min_points: int, where: str) -> Trajectory:
    if isinstance(value, str):
        known = Path(value).suffix.lower() not in (".csv", ".json")
        return get_trajectory(value if known else str(folder / value), min_points=min_points)
    if not isinstance(value, dict) or value.get("builder") not in BUILDERS:
        raise SweepSpecError(f"{where}: a trajectory is a name, a file, or a table with "
                             f"builder = {' or '.join(repr(b) for b in BUILDERS)}")
    arguments = {k: v for k, v in value.items() if k != "builder"}
    try:
        built = BUILDERS[value["builder"]](**arguments)
    except TypeError as exc:
        raise SweepSpecError(f"{where}: {exc}") from None
    except DualArmOptError as exc:
        raise SweepSpecError(f"{where}: {exc}") from None
    if built.n_points < min_points:
        raise SweepSpecError(f"{where}: {built.n_points} points; at least {min_points} needed")
    return built

