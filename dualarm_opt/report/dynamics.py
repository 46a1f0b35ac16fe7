"""A scheme's dynamics as JSON, text and CSV rows (``dualarm-opt dynamics``).

Units: N m for a revolute actuator, N for a prismatic one; rates in rad/s or
m/s. The figures are named for their kind (``peak_torque`` [N m],
``peak_force`` [N], ``peak_speed`` [rad/s], ``peak_linear_speed`` [m/s]), a
scheme's over the actuators of one kind
(:mod:`~dualarm_opt.physics.actuator_kinds`); the force figures are given
where the mechanism has prismatic joints.
Every figure is finite or absent: where a scheme is singular at a path point
its forces are unbounded, and the JSON gives ``null`` (the text
``singular``) with the points listed. Each scheme's ``singularity`` says how
close it comes to an actuation singularity
(:class:`~dualarm_opt.physics.singularity.PathSingularity`): a scheme that
crosses one between two points has finite samples but unbounded forces in
between, and is marked; :func:`singularity_warning` is the one line that
says so.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.physics.dynamics import SchemeDynamics, check_regular
from dualarm_opt.physics.singularity import PathSingularity
from dualarm_opt.report.schemes import json_number, scheme_table
from dualarm_opt.schemes import actuator_names

#: Most schemes one ``dualarm-opt dynamics`` report lists (every candidate, without
#: ``--scheme``): the Stewart platform's 44,868 candidates would take about 90 MB of
#: JSON; the command refuses them and asks for ``--scheme``, or ``select`` ranks them.
MAX_REPORTED_SCHEMES = 5000
#: Schemes a warning names before it counts the rest.
NAMED_IN_WARNING = 3


def singularity_json(found: PathSingularity | None) -> dict[str, Any] | None:
    """A scheme's :class:`~dualarm_opt.physics.singularity.PathSingularity` as JSON (None unknown).

    Points are 0-based path indices; a crossing is the pair of points it lies between.
    """
    if found is None:
        return None
    return {"min_margin": json_number(found.min_margin), "min_margin_point": found.min_margin_point,
            "threshold": found.threshold, "low_margin_points": list(found.low_margin_points),
            "singular_points": list(found.singular_points),
            "crossings": [[i, i + 1] for i in found.crossings],
            "forces_bounded": found.bounded}


def dynamics_json(mechanism: Mechanism, trajectory: str, solver: str,
                  results: Sequence[SchemeDynamics]) -> dict[str, Any]:
    """Per scheme: each actuator's peak and RMS force, peak speed and power; the energy.

    A revolute actuator's figures are ``peak_torque``, ``rms_torque`` [N m]
    and ``peak_speed`` [rad/s], a prismatic one's ``peak_force``,
    ``rms_force`` [N] and ``peak_linear_speed`` [m/s]; a scheme's
    ``peak_torque`` and ``rms_torque`` are over its revolute actuators, and
    where the mechanism has prismatic joints its ``peak_force`` and
    ``rms_force`` over its prismatic ones (0 without one). A figure is
    ``null`` where it is unbounded (the scheme singular at a point);
    ``singularity`` gives the margin, the singular points and the crossings
    (see the module).
    """
    has_prismatic = bool(mechanism.prismatic.any())
    schemes = []
    for result in results:
        names = actuator_names(mechanism, result.scheme.joints)
        actuators = [
            {"joint": joint, "name": name,
             **_actuator_figures(result, k, prismatic),
             "peak_power": json_number(np.abs(result.power[:, k]).max())}
            for k, (joint, name, prismatic) in enumerate(zip(
                result.scheme.joints, names, result.kinds, strict=True))]
        forces = ({"peak_force": json_number(result.peak_force),
                   "rms_force": json_number(result.rms_force)} if has_prismatic else {})
        schemes.append({"joints": list(result.scheme.joints), "labels": list(result.scheme.labels),
                        "actuators": actuators, "peak_torque": json_number(result.peak_torque),
                        "rms_torque": json_number(result.rms_torque), **forces,
                        "peak_power": json_number(result.peak_power),
                        "energy_J": json_number(result.energy_j),
                        "singularity": singularity_json(result.singularity)})
    return {"mechanism": mechanism.name, "trajectory": trajectory, "solver": solver,
            "schemes": schemes}


def _actuator_figures(result: SchemeDynamics, k: int, prismatic: bool) -> dict[str, Any]:
    """Actuator ``k``'s peak and RMS force and peak speed, named for its kind."""
    load, speed = ("force", "linear_speed") if prismatic else ("torque", "speed")
    return {f"peak_{load}": json_number(np.abs(result.torques[:, k]).max()),
            f"rms_{load}": json_number(result.rms_torques[k]),
            f"peak_{speed}": json_number(float(np.abs(result.speeds[:, k]).max()))}


def _figure(value: float) -> str:
    """A figure of the text table: ``singular`` where it is unbounded."""
    return f"{value:.4g}" if np.isfinite(value) else "singular"


def singularity_note(found: PathSingularity | None) -> str:
    """A few words on how the scheme meets a singularity along the path ('' if it does not)."""
    if found is None:
        return ""
    if found.singular_points:
        return f"singular at {len(found.singular_points)} pt"
    if found.crossings:
        first = found.crossings[0]
        more = f" +{len(found.crossings) - 1}" if len(found.crossings) > 1 else ""
        return f"crosses {first}-{first + 1}{more}"
    if found.low_margin_points:
        return f"margin<{found.threshold:g}"
    return ""


def _actuator_block(results: Sequence[SchemeDynamics]) -> list[str]:
    """Per scheme, each actuator's joint and its peak / RMS force, in labelled columns.

    A prismatic actuator's cell ends in ``N``, its unit.
    """
    cells = [[f"J{joint} {_figure(peak)}/{_figure(rms)}{' N' if prismatic else ''}"
              for joint, peak, rms, prismatic in zip(r.scheme.joints,
                                                     np.abs(r.torques).max(axis=0),
                                                     r.rms_torques, r.kinds, strict=True)]
             for r in results]
    count = max((len(row) for row in cells), default=0)
    widths = [max([len(row[k]) for row in cells if k < len(row)] + [len(f"actuator {k + 1}")])
              for k in range(count)]
    header = f"{'#':>3}  " + "  ".join(f"{f'actuator {k + 1}':<{w}}"
                                       for k, w in enumerate(widths))
    rows = [f"{k + 1:>3}  " + "  ".join(f"{c:<{w}}" for c, w in zip(row, widths,
                                                                   strict=False)).rstrip()
            for k, row in enumerate(cells)]
    return ["Per actuator: J<joint number> peak / RMS force over the path [N m; N for a "
            "prismatic actuator]:", header.rstrip(), "-" * len(header.rstrip()), *rows]


def dynamics_text(mechanism: Mechanism, trajectory: str, solver: str,
                  results: Sequence[SchemeDynamics]) -> str:
    """A table of the schemes' figures and singularity margins, then each actuator's forces.

    The peak and the RMS are per kind of actuator: N m over the revolute
    ones, and where the mechanism has prismatic joints N over the prismatic
    ones.
    """
    extra = {"peak [N m]": [_figure(r.peak_torque) for r in results],
             "RMS [N m]": [_figure(r.rms_torque) for r in results]}
    if mechanism.prismatic.any():
        extra["peak [N]"] = [_figure(r.peak_force) for r in results]
        extra["RMS [N]"] = [_figure(r.rms_force) for r in results]
    extra["power [W]"] = [_figure(r.peak_power) for r in results]
    extra["energy [J]"] = [_figure(r.energy_j) for r in results]
    extra["min margin [1]"] = ["" if r.singularity is None else f"{r.singularity.min_margin:.2e}"
                               for r in results]
    extra["singularity"] = [singularity_note(r.singularity) for r in results]
    lines = [f"{mechanism.name} on {trajectory} ({solver}): actuator forces of each scheme "
             "(N m, N for a prismatic actuator; RMS over the path's time; min margin: the "
             "smallest actuation-singularity margin along the path; 'crosses i-j': det K_P "
             "changes sign between points i and j, the forces are unbounded between them)", "",
             scheme_table([r.scheme for r in results], extra), "", *_actuator_block(results)]
    return "\n".join(lines)


def singularity_warning(results: Sequence[SchemeDynamics]) -> str | None:
    """One line on the schemes that meet an actuation singularity along the path, or None.

    It counts the schemes that cross one between two points, those singular
    at a point, and the others whose margin falls below the threshold, and
    names a few of the first two kinds.
    """
    found = [(r.scheme, r.singularity) for r in results if r.singularity is not None]
    crossing = [(s, f) for s, f in found if f.crossings and not f.singular_points]
    singular = [(s, f) for s, f in found if f.singular_points]
    low = [(s, f) for s, f in found if f.bounded and f.low_margin_points]
    if not (crossing or singular or low):
        return None
    threshold = next(f.threshold for _, f in crossing + singular + low)
    total = len(results)
    parts = []
    if crossing:
        named = "; ".join(f"{' '.join(map(str, s.joints))} between points {f.crossings[0]} and "
                          f"{f.crossings[0] + 1}" for s, f in crossing[:NAMED_IN_WARNING])
        parts.append(f"{len(crossing)} of {total} schemes cross one between two path points, "
                     f"where their forces are unbounded ({named}"
                     f"{'; ...' if len(crossing) > NAMED_IN_WARNING else ''})")
    if singular:
        named = "; ".join(f"{' '.join(map(str, s.joints))} at point {f.singular_points[0]}"
                          for s, f in singular[:NAMED_IN_WARNING])
        parts.append(f"{len(singular)} of {total} are singular at a path point, their forces "
                     f"undefined there and reported as null/'singular' ({named}"
                     f"{'; ...' if len(singular) > NAMED_IN_WARNING else ''})")
    if low:
        parts.append(f"{len(low)} more come within a margin of {threshold:g} of one")
    return (f"actuation singularities along the path: {', '.join(parts)}; the dynamic "
            "criteria of 'select' rank the crossing and singular schemes last, and each "
            "scheme's \"singularity\" in --json lists the points")


def dynamics_rows(result: SchemeDynamics, q: FloatArray, qd: FloatArray,
                  qdd: FloatArray) -> list[dict[str, Any]]:
    """One row per point: ``t_s``, each joint's value, rate and acceleration, each actuator's force.

    Columns ``q<j>``, ``qd<j>``, ``qdd<j>`` for every independent joint j
    (1-based across the mechanism; rad or mm and their rates per second) and
    ``tau<j>`` for each actuated joint [N m] or [N]: exactly the values the
    forces were computed from. A scheme singular at a point has no finite
    forces there: :func:`~dualarm_opt.physics.dynamics.check_regular` refuses it.
    """
    check_regular(result)
    n = q.shape[1]
    rows = []
    for i, t in enumerate(result.times_s):
        row: dict[str, Any] = {"t_s": float(t)}
        for prefix, values in (("q", q), ("qd", qd), ("qdd", qdd)):
            row.update({f"{prefix}{j + 1}": float(values[i, j]) for j in range(n)})
        row.update({f"tau{j}": float(result.torques[i, k])
                    for k, j in enumerate(result.scheme.joints)})
        rows.append(row)
    return rows
